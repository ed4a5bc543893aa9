// Importer of a real implant from an OpenSim-JAM model. Where every number comes
// from is written next to the code that reads or computes it, and collected in
// docs/gc6-dm-placement.md.

#include "kneesim/implant/opensim_implant_import.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "kneesim/common/error.h"
#include "kneesim/geometry/mesh_validation.h"
#include "kneesim/implant/implant_placement_check.h"
#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr double kPi = 3.14159265358979323846;

// OpenSim (x anterior, y superior, z lateral; right leg) to kneesim's axes
// (x lateral, y anterior, z proximal): x_G = z_OS, y_G = x_OS, z_G = y_OS.
RotationMatrix OpenSimToKneesimAxes() {
  RotationMatrix M;
  M << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return M;
}

std::string Where(const XMLElement* e) {
  std::string what = std::string("line ") + std::to_string(e->GetLineNum()) + ", <" + e->Name();
  if (const char* name = e->Attribute("name")) what += std::string(" name=\"") + name + "\"";
  return what + ">";
}

// Depth-first search for an element with this tag (any tag if null) and name.
const XMLElement* FindNamed(const XMLElement* root, const char* tag, const std::string& name) {
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* n = e->Attribute("name");
    if (n && name == n && (!tag || std::strcmp(e->Name(), tag) == 0)) return e;
    if (const XMLElement* found = FindNamed(e, tag, name)) return found;
  }
  return nullptr;
}

void FindAll(const XMLElement* root, const char* tag, std::vector<const XMLElement*>& out) {
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), tag) == 0) out.push_back(e);
    FindAll(e, tag, out);
  }
}

class ModelReader {
 public:
  explicit ModelReader(const std::filesystem::path& path) : source_(path.string()) {
    if (!std::filesystem::is_regular_file(path)) {
      throw InputError(source_, "", "the OpenSim model file does not exist");
    }
    if (doc_.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS) {
      throw InputError(source_, "line " + std::to_string(doc_.ErrorLineNum()),
                       std::string("XML error: ") + doc_.ErrorStr());
    }
    root_ = doc_.RootElement();
    if (!root_) throw InputError(source_, "", "empty XML document");
    model_ = root_->FirstChildElement("Model");
    if (!model_) throw InputError(source_, Where(root_), "no <Model> element");
  }

  const std::string& source() const { return source_; }
  const XMLElement* model() const { return model_; }

  const XMLElement* Require(const XMLElement* scope, const char* tag, const std::string& name,
                            const std::string& what) const {
    const XMLElement* e = FindNamed(scope, tag, name);
    if (!e) {
      throw InputError(source_, Where(scope),
                       "no " + what + " <" + tag + " name=\"" + name + "\"> in the model");
    }
    return e;
  }

  const XMLElement* Child(const XMLElement* e, const char* tag) const {
    const XMLElement* c = e->FirstChildElement(tag);
    if (!c) throw InputError(source_, Where(e), std::string("missing <") + tag + ">");
    return c;
  }

  std::string Text(const XMLElement* e, const char* tag) const {
    const char* t = Child(e, tag)->GetText();
    return t ? std::string(t) : std::string();
  }

  std::vector<double> Numbers(const XMLElement* e, const char* tag) const {
    const XMLElement* c = Child(e, tag);
    std::istringstream in(c->GetText() ? c->GetText() : "");
    std::vector<double> values;
    std::string word;
    while (in >> word) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(source_, Where(c), "not a finite number: '" + word + "'");
      }
      values.push_back(v);
    }
    return values;
  }

  Vector3 Vec3(const XMLElement* e, const char* tag) const {
    const std::vector<double> v = Numbers(e, tag);
    if (v.size() != 3) {
      throw InputError(source_, Where(Child(e, tag)),
                       "expected 3 numbers, found " + std::to_string(v.size()));
    }
    return Vector3(v[0], v[1], v[2]);
  }

  double Number(const XMLElement* e, const char* tag) const {
    const std::vector<double> v = Numbers(e, tag);
    if (v.size() != 1) throw InputError(source_, Where(Child(e, tag)), "expected one number");
    return v[0];
  }

  // A frame's own offset: translation (m, in the parent) and body-fixed x-y-z
  // orientation (rad), i.e. R = Rx(a) Ry(b) Rz(c).
  RigidTransform Offset(const XMLElement* frame) const {
    const Vector3 p = Vec3(frame, "translation");
    const Vector3 a = Vec3(frame, "orientation");
    RigidTransform X = RigidTransform::Identity();
    X.linear() = RotX(a.x()) * RotY(a.y()) * RotZ(a.z());
    X.translation() = p;
    return X;
  }

  // Body name of a socket path ("/bodyset/femur_r", "femur_r"), or empty.
  std::string BodyOfPath(const std::string& path) const {
    std::string name = path;
    const std::string prefix = "/bodyset/";
    if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
    if (name.find('/') != std::string::npos) return {};
    const XMLElement* body = FindNamed(model_, "Body", name);
    return body ? name : std::string();
  }

  // Pose of a PhysicalOffsetFrame in the body it is (ultimately) attached to.
  RigidTransform FrameInBody(const XMLElement* frame, std::string* body) const {
    const std::string parent = Text(frame, "socket_parent");
    const RigidTransform X_parent_frame = Offset(frame);
    if (parent == "..") {
      // The owner: <Body|PhysicalOffsetFrame> / <components> / this frame.
      const XMLElement* owner = frame->Parent() ? frame->Parent()->ToElement() : nullptr;
      if (owner) owner = owner->Parent() ? owner->Parent()->ToElement() : nullptr;
      if (owner && std::strcmp(owner->Name(), "Body") == 0) {
        *body = owner->Attribute("name");
        return X_parent_frame;
      }
      if (owner && std::strcmp(owner->Name(), "PhysicalOffsetFrame") == 0) {
        return FrameInBody(owner, body) * X_parent_frame;
      }
      throw InputError(source_, Where(frame), "socket_parent '..' is not a Body or frame");
    }
    const std::string b = BodyOfPath(parent);
    if (b.empty()) {
      throw InputError(source_, Where(frame),
                       "socket_parent '" + parent + "' is not a body of the model");
    }
    *body = b;
    return X_parent_frame;
  }

 private:
  std::string source_;
  XMLDocument doc_;
  const XMLElement* root_ = nullptr;
  const XMLElement* model_ = nullptr;
};

// --- OpenSim functions -------------------------------------------------------

double NaturalCubicSpline(const std::vector<double>& x, const std::vector<double>& y, double t) {
  const std::size_t n = x.size();
  if (t <= x.front()) return y[0] + (y[1] - y[0]) / (x[1] - x[0]) * (t - x[0]);
  if (t >= x.back()) {
    return y[n - 1] + (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]) * (t - x[n - 1]);
  }
  // Second derivatives m with m_0 = m_{n-1} = 0 (tridiagonal, Thomas algorithm).
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double a = h0, b = 2 * (h0 + h1), cc = h1;
    const double r = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    d[i] = (r - a * d[i - 1]) / denom;
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    m[i] = d[i] - c[i] * m[i + 1];
    if (i == 1) break;
  }
  std::size_t k = std::size_t(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
  const double h = x[k + 1] - x[k];
  const double A = (x[k + 1] - t) / h, B = (t - x[k]) / h;
  return A * y[k] + B * y[k + 1] +
         ((A * A * A - A) * m[k] + (B * B * B - B) * m[k + 1]) * h * h / 6.0;
}

double EvaluateFunction(const ModelReader& r, const XMLElement* f, double q) {
  const std::string type = f->Name();
  if (type == "Constant") return r.Number(f, "value");
  if (type == "LinearFunction") {
    const std::vector<double> c = r.Numbers(f, "coefficients");
    if (c.size() != 2) throw InputError(r.source(), Where(f), "expected 2 coefficients");
    return c[0] * q + c[1];
  }
  if (type == "PolynomialFunction") {
    // Coefficients in order of decreasing powers (SimTK::Function::Polynomial).
    double value = 0.0;
    for (double c : r.Numbers(f, "coefficients")) value = value * q + c;
    return value;
  }
  if (type == "SimmSpline" || type == "NaturalCubicSpline") {
    const std::vector<double> x = r.Numbers(f, "x"), y = r.Numbers(f, "y");
    if (x.size() != y.size() || x.size() < 2) {
      throw InputError(r.source(), Where(f), "spline needs as many x as y, at least 2");
    }
    for (std::size_t i = 1; i < x.size(); ++i) {
      if (!(x[i] > x[i - 1])) throw InputError(r.source(), Where(f), "spline x not increasing");
    }
    return NaturalCubicSpline(x, y, q);
  }
  if (type == "MultiplierFunction") {
    const XMLElement* inner = r.Child(f, "function")->FirstChildElement();
    if (!inner) throw InputError(r.source(), Where(f), "MultiplierFunction without a function");
    return r.Number(f, "scale") * EvaluateFunction(r, inner, q);
  }
  throw InputError(r.source(), Where(f), "unsupported OpenSim function type '" + type + "'");
}

// --- joints ------------------------------------------------------------------

struct JointPose {
  std::string parent_body, child_body;
  RigidTransform X_parent_child = RigidTransform::Identity();  // child body in parent body
  std::vector<std::pair<std::string, double>> coordinates;     // as used
};

using CoordinateValues = std::map<std::string, double>;

// Default values of the joint's coordinates, in the order of the model.
std::vector<std::pair<std::string, double>> DefaultCoordinates(const ModelReader& r,
                                                               const std::string& joint_name) {
  const XMLElement* joint = r.Require(r.model(), "CustomJoint", joint_name, "joint");
  std::vector<const XMLElement*> coords;
  FindAll(r.Child(joint, "coordinates"), "Coordinate", coords);
  std::vector<std::pair<std::string, double>> values;
  for (const XMLElement* c : coords) {
    values.emplace_back(c->Attribute("name") ? c->Attribute("name") : "",
                        r.Number(c, "default_value"));
  }
  return values;
}

void RequireCoordinate(const ModelReader& r, const std::string& joint_name,
                       const CoordinateValues& q, const std::string& name) {
  if (q.count(name) == 0) {
    throw InputError(r.source(), "CustomJoint " + joint_name,
                     "no coordinate '" + name + "' in this joint");
  }
}

// Pose of the child body in the parent body for the coordinate values `q` (every
// coordinate of the joint must be present).
JointPose EvaluateCustomJoint(const ModelReader& r, const std::string& joint_name,
                              const CoordinateValues& q) {
  const XMLElement* joint = r.Require(r.model(), "CustomJoint", joint_name, "joint");
  JointPose pose;
  for (const auto& [name, value] : q) pose.coordinates.emplace_back(name, value);

  auto resolve = [&](const char* socket, std::string* body) {
    const std::string name = r.Text(joint, socket);
    const XMLElement* frames = joint->FirstChildElement("frames");
    const XMLElement* frame = frames ? FindNamed(frames, "PhysicalOffsetFrame", name) : nullptr;
    if (frame) return r.FrameInBody(frame, body);
    *body = r.BodyOfPath(name);
    if (body->empty()) {
      throw InputError(r.source(), Where(joint),
                       std::string(socket) + " '" + name + "' is neither a joint frame nor a body");
    }
    return RigidTransform(RigidTransform::Identity());
  };
  const RigidTransform X_pb_pf = resolve("socket_parent_frame", &pose.parent_body);
  const RigidTransform X_cb_cf = resolve("socket_child_frame", &pose.child_body);

  // SpatialTransform (Simbody FunctionBased mobilizer): R_FM = R(f1, a1) R(f2, a2)
  // R(f3, a3), a body-fixed sequence; p_FM = f4 a4 + f5 a5 + f6 a6 in F.
  const XMLElement* st = r.Child(joint, "SpatialTransform");
  const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                          "translation1", "translation2", "translation3"};
  RotationMatrix R_FM = RotationMatrix::Identity();
  Vector3 p_FM = Vector3::Zero();
  for (int i = 0; i < 6; ++i) {
    const XMLElement* axis_element = FindNamed(st, "TransformAxis", names[i]);
    if (!axis_element) {
      throw InputError(r.source(), Where(st), std::string("missing TransformAxis ") + names[i]);
    }
    std::istringstream coord_names(axis_element->FirstChildElement("coordinates") &&
                                           axis_element->FirstChildElement("coordinates")->GetText()
                                       ? axis_element->FirstChildElement("coordinates")->GetText()
                                       : "");
    std::vector<std::string> used;
    for (std::string w; coord_names >> w;) used.push_back(w);
    if (used.size() > 1) {
      throw InputError(r.source(), Where(axis_element),
                       "functions of more than one coordinate are not supported");
    }
    double qi = 0.0;
    if (!used.empty()) {
      const auto it = q.find(used[0]);
      if (it == q.end()) {
        throw InputError(r.source(), Where(axis_element), "unknown coordinate '" + used[0] + "'");
      }
      qi = it->second;
    }
    const XMLElement* function = nullptr;
    for (const XMLElement* e = axis_element->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::strcmp(e->Name(), "coordinates") != 0 && std::strcmp(e->Name(), "axis") != 0) {
        function = e;
        break;
      }
    }
    if (!function) throw InputError(r.source(), Where(axis_element), "no function");
    // A TransformAxis without a coordinate is a constant of the joint.
    const double value = EvaluateFunction(r, function, qi);
    Vector3 axis = r.Vec3(axis_element, "axis");
    if (!(axis.norm() > 0)) throw InputError(r.source(), Where(axis_element), "zero axis");
    axis.normalize();
    if (i < 3) {
      R_FM = R_FM * ExpSO3(value * axis);
    } else {
      p_FM += value * axis;
    }
  }
  RigidTransform X_FM = RigidTransform::Identity();
  X_FM.linear() = R_FM;
  X_FM.translation() = p_FM;
  pose.X_parent_child = X_pb_pf * X_FM * X_cb_cf.inverse();
  return pose;
}

// --- landmarks ---------------------------------------------------------------

struct PathEnd {
  std::string body;
  Vector3 location;  // in the body, m
};

std::vector<PathEnd> PathPoints(const ModelReader& r, const XMLElement* owner) {
  const XMLElement* path = r.Child(owner, "GeometryPath");
  const XMLElement* set = r.Child(path, "PathPointSet");
  const XMLElement* objects = r.Child(set, "objects");
  std::vector<PathEnd> points;
  for (const XMLElement* p = objects->FirstChildElement(); p; p = p->NextSiblingElement()) {
    PathEnd end;
    end.body = r.BodyOfPath(r.Text(p, "socket_parent_frame"));
    if (end.body.empty()) {
      throw InputError(r.source(), Where(p), "path point on an unknown body");
    }
    end.location = r.Vec3(p, "location");
    points.push_back(end);
  }
  if (points.size() < 2) throw InputError(r.source(), Where(owner), "fewer than 2 path points");
  return points;
}

bool HasBundlePrefix(const char* name, const std::string& prefix) {
  if (!name || std::strncmp(name, prefix.c_str(), prefix.size()) != 0) return false;
  const char* rest = name + prefix.size();
  if (*rest == '\0') return false;
  for (; *rest; ++rest) {
    if (*rest < '0' || *rest > '9') return false;
  }
  return true;
}

struct Bundles {
  std::vector<Vector3> proximal_G, distal_G;
  std::vector<double> slack;
};

Vector3 Mean(const std::vector<Vector3>& v) {
  Vector3 s = Vector3::Zero();
  for (const Vector3& p : v) s += p;
  return s / double(v.size());
}

// Medial and lateral halves (by x_G) of a set of attachment points, as centroids.
AttachmentPair SplitMediolateral(std::vector<Vector3> points) {
  std::sort(points.begin(), points.end(),
            [](const Vector3& a, const Vector3& b) { return a.x() < b.x(); });
  const std::size_t half = points.size() / 2;
  AttachmentPair pair;
  pair.medial_G = Mean(std::vector<Vector3>(points.begin(), points.begin() + half));
  pair.lateral_G = Mean(std::vector<Vector3>(points.end() - half, points.end()));
  return pair;
}

// --- geometry ----------------------------------------------------------------

// Heights within this of a compartment's minimum count as its lowest region, m. The
// GC6 insert and femoral condyles are straight (cylindrical) in the coronal plane
// over ~15-20 mm, so "the lowest point" is a line there; the centroid of the lowest
// region is its middle, and for a dished surface it is the lowest point itself
// (0.05 mm of depth is a ~2 mm circle on a 40 mm radius).
constexpr double kLowestRegionDepth = 0.05e-3;

// Vertices of an open patch within `distance` of its boundary (edges used by one
// triangle): the rims of the GC6 patches dip or curl, so they are not "lowest".
std::vector<bool> NearBoundary(const TriangleMesh& patch, double distance) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> edge_use;
  for (const auto& tri : patch.triangles) {
    for (int c = 0; c < 3; ++c) {
      const std::int32_t a = tri[c], b = tri[(c + 1) % 3];
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<Vector3> boundary;
  for (const auto& [edge, uses] : edge_use) {
    if (uses == 1) {
      boundary.push_back(patch.vertices[edge.first]);
      boundary.push_back(patch.vertices[edge.second]);
    }
  }
  // Boundary vertices hashed into cubic cells of side `distance`: a vertex's boundary
  // neighbours within `distance` lie in its own cell or the 26 around it, so the scan
  // is O(vertices + boundary) rather than their product (a run checks this).
  std::vector<bool> near(patch.vertex_count(), false);
  if (boundary.empty() || !(distance > 0)) return near;
  auto cell_of = [distance](const Vector3& p) {
    return Eigen::Vector3i(int(std::floor(p.x() / distance)), int(std::floor(p.y() / distance)),
                           int(std::floor(p.z() / distance)));
  };
  auto key = [](const Eigen::Vector3i& c) {
    return (std::int64_t(c.x() & 0x1fffff) << 42) | (std::int64_t(c.y() & 0x1fffff) << 21) |
           std::int64_t(c.z() & 0x1fffff);
  };
  std::unordered_map<std::int64_t, std::vector<Vector3>> cells;
  for (const Vector3& b : boundary) cells[key(cell_of(b))].push_back(b);
  for (std::size_t i = 0; i < patch.vertex_count(); ++i) {
    const Vector3& v = patch.vertices[i];
    const Eigen::Vector3i c = cell_of(v);
    for (int dx = -1; dx <= 1 && !near[i]; ++dx)
      for (int dy = -1; dy <= 1 && !near[i]; ++dy)
        for (int dz = -1; dz <= 1 && !near[i]; ++dz) {
          const auto it = cells.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (const Vector3& b : it->second)
            if ((v - b).norm() < distance) {
              near[i] = true;
              break;
            }
        }
  }
  return near;
}

// Area-weighted centroid of the triangles of one side of a patch (x < split, or
// x > split when `lateral`), at least kRimExclusion from the patch boundary, whose
// three vertices lie within kLowestRegionDepth of that side's lowest such vertex.
Vector3 LowestRegionCentroid(const TriangleMesh& patch, double split, bool lateral) {
  constexpr double kRimExclusion = 3e-3;  // m: the GC6 insert's rim dips 0.1 mm
  const std::vector<bool> rim = NearBoundary(patch, kRimExclusion);
  auto candidate = [&](std::int32_t i) {
    return !rim[std::size_t(i)] && (patch.vertices[std::size_t(i)].x() > split) == lateral;
  };
  double z_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < patch.vertex_count(); ++i) {
    if (candidate(std::int32_t(i))) z_min = std::min(z_min, patch.vertices[i].z());
  }
  KNEESIM_DEMAND(std::isfinite(z_min));
  Vector3 sum = Vector3::Zero();
  double area = 0.0;
  for (std::size_t t = 0; t < patch.triangle_count(); ++t) {
    const auto i = std::int32_t(t);
    bool in = true;
    for (int c = 0; c < 3; ++c) {
      in = in && candidate(patch.triangles[t][c]) &&
           patch.vertex(i, c).z() <= z_min + kLowestRegionDepth;
    }
    if (!in) continue;
    const double a = patch.CalcTriangleArea(i);
    sum += a * (patch.vertex(i, 0) + patch.vertex(i, 1) + patch.vertex(i, 2)) / 3.0;
    area += a;
  }
  if (!(area > 0)) {  // a single lowest vertex (sharp dish): take it
    for (std::size_t i = 0; i < patch.vertex_count(); ++i) {
      if (candidate(std::int32_t(i)) && patch.vertices[i].z() == z_min) return patch.vertices[i];
    }
  }
  return sum / area;
}

// Least-squares circle through 2-D points: algebraic (Kasa) start, then Gauss-Newton
// on the geometric residuals |p - c| - r.
void FitCircle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d* centre, double* radius) {
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A.row(Eigen::Index(i)) << 2 * pts[i].x(), 2 * pts[i].y(), 1;
    b(Eigen::Index(i)) = pts[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  Eigen::Vector2d c(s(0), s(1));
  double r = std::sqrt(std::max(0.0, s(2) + c.squaredNorm()));
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::MatrixXd J(pts.size(), 3);
    Eigen::VectorXd f(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d d = pts[i] - c;
      const double n = d.norm();
      f(Eigen::Index(i)) = n - r;
      J.row(Eigen::Index(i)) << -d.x() / n, -d.y() / n, -1;
    }
    const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-f);
    c += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-12) break;
  }
  *centre = c;
  *radius = r;
}

// Closest approach of one condyle (x < 0 medial, x > 0 lateral) of the femoral
// patch to the insert patch: the smallest signed distance of the condyle's distal
// vertices (within kDistalBand of its lowest vertex in z), m; negative = overlap.
double CondyleClearance(const TriangleMesh& femur_G, const TriangleMesh& insert_G, bool lateral) {
  constexpr double kDistalBand = 5e-3;  // m: the part that can touch in extension
  double z_min = std::numeric_limits<double>::infinity();
  for (const Vector3& v : femur_G.vertices) {
    if ((v.x() > 0) == lateral) z_min = std::min(z_min, v.z());
  }
  std::vector<Vector3> distal;
  for (const Vector3& v : femur_G.vertices) {
    if ((v.x() > 0) == lateral && v.z() < z_min + kDistalBand) distal.push_back(v);
  }
  double clearance = std::numeric_limits<double>::infinity();
  for (const SurfaceDistance& d : CalcSurfaceDistances(insert_G, distal)) {
    clearance = std::min(clearance, d.over_face ? d.signed_distance : std::abs(d.signed_distance));
  }
  return clearance;
}

// Smallest signed distance of the dome's vertices from the femoral patch, m.
double DomeClearance(const TriangleMesh& dome_G, const TriangleMesh& femur_G) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const SurfaceDistance& d : CalcSurfaceDistances(femur_G, dome_G.vertices)) {
    clearance = std::min(clearance, d.over_face ? d.signed_distance : std::abs(d.signed_distance));
  }
  return clearance;
}

TriangleMesh Transformed(TriangleMesh mesh, const RigidTransform& X) {
  mesh.Transform(X);
  return mesh;
}

}  // namespace

// Sagittal circle of one condyle: the femoral vertices within a slab of half width
// `half_width` about the middle of the condyle's lowest region, projected on the
// y-z plane; the fit keeps the points from the slab's lowest point to `arc`
// posterior of it (angles about the current centre) and iterates until that
// selection is stable.
CondyleCircleFit FitCondyleCircle(const TriangleMesh& femur, bool lateral, double arc,
                                  double half_width) {
  CondyleCircleFit fit;
  const char* side = lateral ? "lateral" : "medial";
  bool any_on_side = false;
  for (const Vector3& v : femur.vertices) any_on_side = any_on_side || (v.x() > 0) == lateral;
  if (!any_on_side)
    throw InputError("femoral contact mesh", "",
                     std::string("no vertex on the ") + side + " side (x_G " + (lateral ? "> 0" : "< 0") +
                         "): no condyle there to fit the sagittal circle to");
  const Vector3 middle = LowestRegionCentroid(femur, 0.0, lateral);
  std::vector<Eigen::Vector2d> slab;
  Vector3 low(0, 0, std::numeric_limits<double>::infinity());
  for (const Vector3& v : femur.vertices) {
    if (std::abs(v.x() - middle.x()) >= half_width) continue;
    slab.emplace_back(v.y(), v.z());
    if (v.z() < low.z()) low = v;
  }
  if (slab.size() < 5)
    throw InputError("femoral contact mesh", "",
                     std::string("fewer than 5 vertices in the ") + side + " condyle's sagittal slab: no circle fit");
  fit.lowest_point_G = low;
  const Eigen::Vector2d low2(low.y(), low.z());
  // Start: a circle of 40 mm (a typical distal radius) tangent at the lowest point.
  Eigen::Vector2d centre = low2 + Eigen::Vector2d(0, 0.040);
  double radius = 0.040;
  std::vector<Eigen::Vector2d> used;
  for (int iteration = 0; iteration < 30; ++iteration) {
    // Angle from "straight down" toward posterior (-y) about the centre.
    auto angle = [&](const Eigen::Vector2d& p) {
      return std::atan2(-(p.x() - centre.x()), -(p.y() - centre.y()));
    };
    const double a0 = angle(low2);
    std::vector<Eigen::Vector2d> next;
    for (const Eigen::Vector2d& p : slab) {
      const double a = angle(p) - a0;
      // Within 3 mm of the current circle: the articular sheet, not another one.
      if (a >= -1e-9 && a <= arc && std::abs((p - centre).norm() - radius) < 3e-3) {
        next.push_back(p);
      }
    }
    if (next.size() < 5) break;
    const bool same = next.size() == used.size() &&
                      std::equal(next.begin(), next.end(), used.begin(),
                                 [](const auto& a, const auto& b) { return a == b; });
    used = next;
    FitCircle(used, &centre, &radius);
    if (same) break;
  }
  if (used.size() < 5)
    throw InputError("femoral contact mesh", "",
                     std::string("fewer than 5 vertices of the ") + side +
                         " condyle lie on a circle from its lowest point posteriorly: no circle fit");
  double sum = 0.0;
  for (const Eigen::Vector2d& p : used) {
    const double e = (p - centre).norm() - radius;
    sum += e * e;
  }
  fit.centre_G = Vector3(middle.x(), centre.x(), centre.y());
  fit.radius = radius;
  fit.rms_residual = std::sqrt(sum / double(used.size()));
  fit.point_count = int(used.size());
  return fit;
}


namespace {

// The import's steps, in order, sharing what each finds: the implant frames on
// their bones, G (axes and origin), the seated tibio-femoral and patello-femoral
// poses, the parts in G, the soft-tissue landmarks and the centre of rotation.
class OpenSimImport {
 public:
  OpenSimImport(const OpenSimImportOptions& options, OpenSimImportReport* report)
      : options_(options),
        r_(options.osim_path),
        mesh_dir_(options.mesh_dir.empty() ? options.osim_path.parent_path() : options.mesh_dir),
        rep_(report ? *report : local_report_) {}

  ImplantDescription Run() {
    ReadImplantFrames();
    PlaceGround();
    SeatFemur();
    SeatPatella();
    ImplantDescription implant = AssembleParts();
    ReadSoftTissueLandmarks(&implant.landmarks);
    FitCentreOfRotation(implant);
    FillReport();
    return implant;
  }

 private:
  // 1. Implant frames on their bones (PhysicalOffsetFrame translation/orientation).
  RigidTransform ImplantFrame(const std::string& body_name, const std::string& frame_name) const {
    const XMLElement* body = r_.Require(r_.model(), "Body", body_name, "body");
    const XMLElement* frame = r_.Require(body, "PhysicalOffsetFrame", frame_name, "implant frame");
    std::string owner;
    const RigidTransform X = r_.FrameInBody(frame, &owner);
    if (owner != body_name) {
      throw InputError(r_.source(), Where(frame), "frame is on body '" + owner + "', not '" + body_name + "'");
    }
    return X;
  }

  void ReadImplantFrames() {
    X_femur_fimp_ = ImplantFrame(options_.femur_body, options_.femur_implant_frame);
    X_tibia_timp_ = ImplantFrame(options_.tibia_body, options_.tibia_implant_frame);
    X_patella_pimp_ = ImplantFrame(options_.patella_body, options_.patella_implant_frame);
  }

  TriangleMesh Read(const std::string& file) const {
    const std::filesystem::path path = mesh_dir_ / file;
    if (!std::filesystem::is_regular_file(path)) {
      throw InputError(path.string(), "", "the mesh file does not exist");
    }
    MeshReadOptions read_options;
    read_options.unit = options_.mesh_unit;
    return ReadMeshFile(path, read_options);
  }
  // A contact mesh is refused with degenerate triangles, as an implant description's is.
  TriangleMesh ReadContact(const std::string& file) const {
    TriangleMesh mesh = Read(file);
    RefuseDegenerateContactMesh(mesh, (mesh_dir_ / file).string());
    return mesh;
  }
  TriangleMesh ReadOptional(const std::string& file) const { return file.empty() ? TriangleMesh{} : Read(file); }

  // 2. G's axes: the insert frame's axes relabelled as kneesim's (the signed
  // permutation nearest to the insert's axes seen in the tibia's kneesim axes).
  // 3. Origin O: midpoint of the insert's dwell points (middles of the lowest
  // regions of its articular patch, medial x < middle of the patch, lateral x >).
  void PlaceGround() {
    const RotationMatrix M = OpenSimToKneesimAxes();
    const RotationMatrix A = M * X_tibia_timp_.linear();  // insert axes in tibia-kneesim axes
    RotationMatrix P = RotationMatrix::Zero();
    for (int col = 0; col < 3; ++col) {
      Eigen::Index row = 0;
      A.col(col).cwiseAbs().maxCoeff(&row);
      P(row, col) = A(row, col) > 0 ? 1.0 : -1.0;
    }
    if (!(std::abs(P.determinant() - 1.0) < 1e-9)) {
      throw InputError(r_.source(), options_.tibia_implant_frame,
                       "the insert frame's axes are not near any axis permutation of the tibia's");
    }
    // R_G_timp = P, so R_G_tibia = P * R_tibia_timp^T.
    X_G_tibia_ = RigidTransform::Identity();
    X_G_tibia_.linear() = P * X_tibia_timp_.linear().transpose();

    insert_patch_ = Transformed(ReadContact(options_.insert_contact_file), X_G_tibia_ * X_tibia_timp_);
    const auto bounds = insert_patch_.CalcBounds();
    const double split = 0.5 * (bounds[0].x() + bounds[1].x());
    dwell_medial0_ = LowestRegionCentroid(insert_patch_, split, false);
    dwell_lateral0_ = LowestRegionCentroid(insert_patch_, split, true);
    p_G0_O_ = 0.5 * (dwell_medial0_ + dwell_lateral0_);
    X_G_tibia_.translation() = -p_G0_O_;
    RigidTransform shift = RigidTransform::Identity();
    shift.translation() = -p_G0_O_;
    insert_patch_.Transform(shift);
    X_G_timp_ = X_G_tibia_ * X_tibia_timp_;
  }

  RigidTransform FemurPose(const CoordinateValues& q) const {  // X_G_femur
    const JointPose knee = EvaluateCustomJoint(r_, options_.knee_joint, q);
    if (knee.parent_body != options_.femur_body || knee.child_body != options_.tibia_body) {
      throw InputError(r_.source(), "CustomJoint " + options_.knee_joint,
                       "joins '" + knee.parent_body + "' to '" + knee.child_body + "', expected '" +
                           options_.femur_body + "' to '" + options_.tibia_body + "'");
    }
    return RigidTransform(X_G_tibia_ * knee.X_parent_child.inverse());
  }
  Eigen::Vector2d CondyleClearances(const CoordinateValues& q) const {
    const TriangleMesh femur = Transformed(femur_patch_F_, FemurPose(q) * X_femur_fimp_);
    return Eigen::Vector2d(CondyleClearance(femur, insert_patch_, false),
                           CondyleClearance(femur, insert_patch_, true));
  }

  // 4. Tibio-femoral pose: the model's default coordinates, knee flexion 0; then,
  // if asked, the adduction and the proximal translation re-solved so both condyles
  // just touch the insert (Newton on the two closest-approach distances).
  void SeatFemur() {
    knee_defaults_ = DefaultCoordinates(r_, options_.knee_joint);
    knee_q_ = CoordinateValues(knee_defaults_.begin(), knee_defaults_.end());
    RequireCoordinate(r_, options_.knee_joint, knee_q_, options_.knee_flexion_coordinate);
    knee_q_[options_.knee_flexion_coordinate] = 0.0;
    femur_patch_F_ = ReadContact(options_.femoral_contact_file);
    {
      const Eigen::Vector2d g = CondyleClearances(knee_q_);
      rep_.unseated_condyle_clearance_medial = g(0);
      rep_.unseated_condyle_clearance_lateral = g(1);
    }
    if (options_.seat_femur_on_insert) SolveFemurSeating();
    X_G_femur_ = FemurPose(knee_q_);
    X_G_fimp_ = X_G_femur_ * X_femur_fimp_;
    femur_patch_ = Transformed(femur_patch_F_, X_G_fimp_);
  }

  void SolveFemurSeating() {
    RequireCoordinate(r_, options_.knee_joint, knee_q_, options_.knee_adduction_coordinate);
    RequireCoordinate(r_, options_.knee_joint, knee_q_, options_.knee_proximal_coordinate);
    const std::string& add = options_.knee_adduction_coordinate;
    const std::string& ty = options_.knee_proximal_coordinate;
    constexpr double kTolerance = 1e-7;  // m: far below mesh precision (float STL ~1e-8 m)
    constexpr double kStepRotation = 1e-4, kStepTranslation = 1e-5;  // rad, m
    for (int iteration = 0; iteration < 30; ++iteration) {
      const Eigen::Vector2d g = CondyleClearances(knee_q_);
      if (g.cwiseAbs().maxCoeff() < kTolerance) return;
      Eigen::Matrix2d J;
      CoordinateValues q = knee_q_;
      q[add] += kStepRotation;
      J.col(0) = (CondyleClearances(q) - g) / kStepRotation;
      q = knee_q_;
      q[ty] += kStepTranslation;
      J.col(1) = (CondyleClearances(q) - g) / kStepTranslation;
      const Eigen::Vector2d step = J.fullPivLu().solve(-g);
      if (!step.allFinite()) break;
      knee_q_[add] += step(0);
      knee_q_[ty] += step(1);
    }
    throw InputError(r_.source(), "CustomJoint " + options_.knee_joint,
                     "could not seat the femoral component on the insert by varying '" + add + "' and '" + ty + "'");
  }

  RigidTransform PatellaPose(const CoordinateValues& q) const {  // X_G_patella
    const JointPose pf = EvaluateCustomJoint(r_, options_.patellofemoral_joint, q);
    if (pf.parent_body != options_.femur_body || pf.child_body != options_.patella_body) {
      throw InputError(r_.source(), "CustomJoint " + options_.patellofemoral_joint,
                       "joins '" + pf.parent_body + "' to '" + pf.child_body + "', expected '" +
                           options_.femur_body + "' to '" + options_.patella_body + "'");
    }
    return RigidTransform(X_G_femur_ * pf.X_parent_child);
  }
  double DomeClearanceAt(const CoordinateValues& q) const {
    return DomeClearance(Transformed(dome_F_, PatellaPose(q) * X_patella_pimp_), femur_patch_);
  }

  // 5. Patello-femoral pose: the model's defaults; then, if asked, the anterior
  // translation re-solved so the dome just touches the femoral patch (secant).
  void SeatPatella() {
    pf_defaults_ = DefaultCoordinates(r_, options_.patellofemoral_joint);
    pf_q_ = CoordinateValues(pf_defaults_.begin(), pf_defaults_.end());
    dome_F_ = ReadContact(options_.patella_contact_file);
    rep_.unseated_dome_clearance = DomeClearanceAt(pf_q_);
    if (options_.seat_patella_on_femur) SolvePatellaSeating();
    X_G_patella_ = PatellaPose(pf_q_);
    X_G_pimp_ = X_G_patella_ * X_patella_pimp_;
  }

  void SolvePatellaSeating() {
    RequireCoordinate(r_, options_.patellofemoral_joint, pf_q_, options_.patella_anterior_coordinate);
    const std::string& tx = options_.patella_anterior_coordinate;
    constexpr double kTolerance = 1e-7;  // m
    double x0 = pf_q_[tx], g0 = DomeClearanceAt(pf_q_);
    if (std::abs(g0) < kTolerance) return;
    double x1 = x0 - g0;  // first guess: the clearance along the coordinate
    for (int iteration = 0; iteration < 30; ++iteration) {
      pf_q_[tx] = x1;
      const double g1 = DomeClearanceAt(pf_q_);
      if (std::abs(g1) < kTolerance) return;
      if (!(std::abs(g1 - g0) > 0)) break;
      const double x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
      x0 = x1;
      g0 = g1;
      x1 = x2;
    }
    throw InputError(r_.source(), "CustomJoint " + options_.patellofemoral_joint,
                     "could not seat the patellar button on the femoral component by varying '" + tx + "'");
  }

  // 6. The parts in G.
  ImplantDescription AssembleParts() {
    ImplantDescription implant;
    implant.name = "OpenSim implant " + options_.osim_path.filename().string();
    implant.source = options_.osim_path.string();
    implant.femoral_component.name = "femoral_component";
    implant.femoral_component.contact_surface_G = std::move(femur_patch_);
    implant.femoral_component.body_G = Transformed(ReadOptional(options_.femoral_body_file), X_G_fimp_);
    implant.tibial_insert.name = "tibial_insert";
    implant.tibial_insert.contact_surface_G = std::move(insert_patch_);
    implant.tibial_insert.body_G = Transformed(ReadOptional(options_.insert_body_file), X_G_timp_);
    implant.patellar_button.name = "patellar_button";
    implant.patellar_button.contact_surface_G = Transformed(dome_F_, X_G_pimp_);
    implant.patellar_button.body_G = Transformed(ReadOptional(options_.patella_body_file), X_G_pimp_);
    implant.patella_bone.name = "patella_bone";
    implant.patella_bone.body_G = Transformed(ReadOptional(options_.patella_bone_file), X_G_patella_);
    implant.landmarks.dwell_point_medial_G = dwell_medial0_ - p_G0_O_;
    implant.landmarks.dwell_point_lateral_G = dwell_lateral0_ - p_G0_O_;
    return implant;
  }

  Vector3 ToG(const PathEnd& end) const {
    if (end.body == options_.femur_body) return X_G_femur_ * end.location;
    if (end.body == options_.tibia_body) return X_G_tibia_ * end.location;
    if (end.body == options_.patella_body) return X_G_patella_ * end.location;
    throw InputError(r_.source(), "path point", "on body '" + end.body + "', not on the femur, tibia or patella");
  }

  // The ligament bundles named prefix<number>, each with one end on each body.
  Bundles ReadBundles(const std::vector<const XMLElement*>& ligaments, const std::string& prefix,
                      const std::string& proximal_body, const std::string& distal_body) const {
    Bundles b;
    for (const XMLElement* e : ligaments) {
      if (!HasBundlePrefix(e->Attribute("name"), prefix)) continue;
      const std::vector<PathEnd> points = PathPoints(r_, e);
      const PathEnd& first = points.front();
      const PathEnd& last = points.back();
      const PathEnd* prox = first.body == proximal_body ? &first : last.body == proximal_body ? &last : nullptr;
      const PathEnd* dist = first.body == distal_body ? &first : last.body == distal_body ? &last : nullptr;
      if (!prox || !dist || prox == dist) {
        throw InputError(r_.source(), Where(e), "ends are not on '" + proximal_body + "' and '" + distal_body + "'");
      }
      b.proximal_G.push_back(ToG(*prox));
      b.distal_G.push_back(ToG(*dist));
      b.slack.push_back(r_.Number(e, "slack_length"));
    }
    if (b.proximal_G.size() < 2) {
      throw InputError(r_.source(), "Blankevoort1991Ligament " + prefix + "*",
                       "fewer than 2 bundles named " + prefix + "<number> in the model");
    }
    return b;
  }

  static LigamentSummary Summarise(const std::string& name, const Bundles& b) {
    LigamentSummary s;
    s.name = name;
    s.bundle_count = int(b.proximal_G.size());
    s.proximal_centroid_G = Mean(b.proximal_G);
    s.distal_centroid_G = Mean(b.distal_G);
    s.centroid_length = (s.proximal_centroid_G - s.distal_centroid_G).norm();
    double length = 0.0, slack = 0.0;
    for (std::size_t i = 0; i < b.proximal_G.size(); ++i) {
      length += (b.proximal_G[i] - b.distal_G[i]).norm();
      slack += b.slack[i];
    }
    s.mean_bundle_length = length / double(b.proximal_G.size());
    s.mean_slack_length = slack / double(b.proximal_G.size());
    return s;
  }

  // Quadriceps: a vastus. Proximal patellar pole = the patellar insertion (first
  // patella path point); origin = the last femur-fixed path point before it (the
  // femoral via point that sets the line of pull in extension).
  void ReadVastus(const std::string& muscle, Vector3* origin_G, Vector3* insertion_G) const {
    const XMLElement* e = r_.Require(r_.model(), nullptr, muscle, "muscle");
    const std::vector<PathEnd> points = PathPoints(r_, e);
    std::size_t k = 0;
    while (k < points.size() && points[k].body != options_.patella_body) ++k;
    if (k == points.size() || k == 0 || points[k - 1].body != options_.femur_body) {
      throw InputError(r_.source(), Where(e), "expected femoral path points followed by a patellar insertion");
    }
    *origin_G = ToG(points[k - 1]);
    *insertion_G = ToG(points[k]);
  }

  // 7. Landmarks: the collaterals', the patellar tendon's and the vasti's ends.
  void ReadSoftTissueLandmarks(ImplantLandmarks* lm) {
    std::vector<const XMLElement*> ligaments;
    FindAll(r_.model(), "Blankevoort1991Ligament", ligaments);
    const Bundles mcl = ReadBundles(ligaments, options_.mcl_prefix, options_.femur_body, options_.tibia_body);
    const Bundles lcl = ReadBundles(ligaments, options_.lcl_prefix, options_.femur_body, options_.tibia_body);
    const Bundles pt =
        ReadBundles(ligaments, options_.patellar_tendon_prefix, options_.patella_body, options_.tibia_body);
    lm->femoral_epicondyle_medial_G = Mean(mcl.proximal_G);
    lm->tibial_mcl_attachment_G = Mean(mcl.distal_G);
    lm->femoral_epicondyle_lateral_G = Mean(lcl.proximal_G);
    lm->tibial_lcl_attachment_G = Mean(lcl.distal_G);
    lm->patella_distal_pole = SplitMediolateral(pt.proximal_G);
    lm->tibial_tuberosity = SplitMediolateral(pt.distal_G);
    ReadVastus(options_.quadriceps_medial_muscle, &lm->quadriceps_origin.medial_G, &lm->patella_proximal_pole.medial_G);
    ReadVastus(options_.quadriceps_lateral_muscle, &lm->quadriceps_origin.lateral_G,
               &lm->patella_proximal_pole.lateral_G);
    // Patella centre: the patella body origin (the button frame's translation in the
    // patella body is read from the model; 0 for GC6), so P coincides with OpenSim's
    // patella frame and pf_r kinematics compare directly.
    lm->patella_centre_G = X_G_patella_.translation();
    rep_.ligaments = {Summarise(options_.mcl_prefix, mcl), Summarise(options_.lcl_prefix, lcl),
                      Summarise(options_.patellar_tendon_prefix, pt)};
  }

  // 8. Centre of rotation C: mean of the medial and lateral condyle circle centres.
  void FitCentreOfRotation(ImplantDescription& implant) {
    const TriangleMesh& femur = implant.femoral_component.contact_surface_G;
    rep_.medial_condyle = FitCondyleCircle(femur, false, options_.condyle_fit_arc, options_.condyle_slab_half_width);
    rep_.lateral_condyle = FitCondyleCircle(femur, true, options_.condyle_fit_arc, options_.condyle_slab_half_width);
    implant.landmarks.p_GC = 0.5 * (rep_.medial_condyle.centre_G + rep_.lateral_condyle.centre_G);
  }

  void FillReport() {
    rep_.osim_path = options_.osim_path;
    rep_.mesh_dir = mesh_dir_;
    rep_.X_G_femoral_component = X_G_fimp_;
    rep_.X_G_tibial_insert = X_G_timp_;
    rep_.X_G_patellar_button = X_G_pimp_;
    rep_.X_G_tibia_body = X_G_tibia_;
    rep_.knee_coordinates_model = knee_defaults_;
    rep_.knee_coordinates.clear();
    for (const auto& [name, value] : knee_defaults_) rep_.knee_coordinates.emplace_back(name, knee_q_[name]);
    rep_.patellofemoral_coordinates_model = pf_defaults_;
    rep_.patellofemoral_coordinates.clear();
    for (const auto& [name, value] : pf_defaults_) rep_.patellofemoral_coordinates.emplace_back(name, pf_q_[name]);
    rep_.femur_seated = options_.seat_femur_on_insert;
    rep_.patella_seated = options_.seat_patella_on_femur;
  }

  const OpenSimImportOptions& options_;
  const ModelReader r_;
  const std::filesystem::path mesh_dir_;
  OpenSimImportReport local_report_;
  OpenSimImportReport& rep_;
  // Implant frames in their bodies.
  RigidTransform X_femur_fimp_, X_tibia_timp_, X_patella_pimp_;
  // G: the tibia, the insert, and the insert patch's dwell points before O moved.
  RigidTransform X_G_tibia_, X_G_timp_;
  TriangleMesh insert_patch_;
  Vector3 dwell_medial0_, dwell_lateral0_, p_G0_O_;
  // Tibio-femoral pose.
  std::vector<std::pair<std::string, double>> knee_defaults_;
  CoordinateValues knee_q_;
  TriangleMesh femur_patch_F_, femur_patch_;
  RigidTransform X_G_femur_, X_G_fimp_;
  // Patello-femoral pose.
  std::vector<std::pair<std::string, double>> pf_defaults_;
  CoordinateValues pf_q_;
  TriangleMesh dome_F_;
  RigidTransform X_G_patella_, X_G_pimp_;
};

}  // namespace

ImplantDescription ImportOpenSimImplant(const OpenSimImportOptions& options, OpenSimImportReport* report) {
  return OpenSimImport(options, report).Run();
}

OpenSimImportOptions Gc6DmImportOptions(const std::filesystem::path& gc6_dir) {
  OpenSimImportOptions options;
  options.osim_path = gc6_dir / "DM.osim";
  options.mesh_dir = gc6_dir;
  return options;
}

ImplantDescription LoadGc6DmImplant(const std::filesystem::path& gc6_dir,
                                    OpenSimImportReport* report) {
  if (!std::filesystem::is_directory(gc6_dir)) {
    throw InputError(gc6_dir.string(), "",
                     "the Grand Challenge 6 folder does not exist (expected DM.osim and the "
                     "implant STL files there, e.g. ../shared/implants/gc6-dm)");
  }
  const OpenSimImportOptions options = Gc6DmImportOptions(gc6_dir);
  for (const std::string& file :
       {std::string("DM.osim"), options.femoral_contact_file, options.femoral_body_file,
        options.insert_contact_file, options.insert_body_file, options.patella_contact_file,
        options.patella_body_file, options.patella_bone_file}) {
    if (!std::filesystem::is_regular_file(gc6_dir / file)) {
      throw InputError((gc6_dir / file).string(), "",
                       "missing from the Grand Challenge 6 folder " + gc6_dir.string());
    }
  }
  ImplantDescription implant = ImportOpenSimImplant(options, report);
  implant.name = "gc6-dm";
  return implant;
}

}  // namespace kneesim
