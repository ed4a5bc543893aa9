#include "kneesim/output/knee_vtk_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/geometry/mesh_proximity.h"
#include "kneesim/math/rotation.h"
#include "kneesim/output/run_summary.h"

namespace kneesim {
namespace {

VtkDataArray MakeArray(const char* name, int components = 1, VtkDataArray::Type type = VtkDataArray::Type::kFloat32) {
  VtkDataArray array;
  array.name = name;
  array.components = components;
  array.type = type;
  return array;
}

constexpr double kMm = 1.0 / units::kMillimetre;
constexpr double kMm2 = kMm * kMm;
constexpr double kMPa = 1.0 / units::kMegapascal;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per-vertex contact values of one surface, SI units, forces in G.
struct SurfaceValues {
  explicit SurfaceValues(std::size_t n)
      : normal_force(n, 0.0), force_G(n, Vector3::Zero()), gap_sum(n, 0.0), gap_weight(n, 0.0),
        permanent_set(n, 0.0) {}
  std::vector<double> normal_force;  // sum of p a received, N
  std::vector<Vector3> force_G;      // N
  std::vector<double> gap_sum, gap_weight;
  std::vector<double> permanent_set;  // m (polyethylene nodes only)
};

// The nodes' own values (the node surface of `pair`).
void AddNodeValues(const MeshContactPair& pair, const MeshContactState& state, SurfaceValues* v) {
  const MeshContactResults& s = state.results;
  for (int i = 0; i < pair.node_count(); ++i) {
    v->normal_force[i] += s.pressure[i] * pair.node_areas()[i];
    v->force_G[i] += s.force_B_W[i];
    v->gap_sum[i] += s.gap[i];
    v->gap_weight[i] += 1.0;
  }
  if (pair.normal_law().HasPermanentSet()) v->permanent_set = pair.CalcPermanentSets(state);
}

// Each node's reaction, at its closest point on the master, shared among the
// triangle's vertices by barycentric weights (which sum to 1, so totals are kept).
void AddMasterValues(const MeshContactPair& pair, const MeshContactState& state, SurfaceValues* v) {
  const TriangleMesh& mesh = pair.master().mesh();
  const MeshContactResults& s = state.results;
  for (int i = 0; i < pair.node_count(); ++i) {
    const std::int32_t t = state.caches.hint_triangle[pair.slot_of_node(i)];
    if (t < 0) continue;  // never queried: far from the master all along
    const Vector3 &a = mesh.vertex(t, 0), &b = mesh.vertex(t, 1), &c = mesh.vertex(t, 2);
    const Vector3 y_A = s.last_X_AB * pair.node_positions_B()[i];  // y_A is stale in skipped clusters
    const Vector3 q = CalcClosestPointOnTriangle(y_A, a, b, c).first;
    const Vector3 w = CalcBarycentric(q, a, b, c);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t vertex = mesh.triangles[t][k];
      v->normal_force[vertex] += w(k) * s.pressure[i] * pair.node_areas()[i];
      v->force_G[vertex] -= w(k) * s.force_B_W[i];
      v->gap_sum[vertex] += w(k) * s.gap[i];
      v->gap_weight[vertex] += w(k);
    }
  }
}

VtkPolyData MakeSurface(const TriangleMesh& mesh_B, const RigidTransform& X_GB, const std::vector<double>& area,
                        const SurfaceValues& v) {
  VtkPolyData d;
  const std::size_t n = mesh_B.vertex_count();
  d.points.reserve(n);
  for (const Vector3& p : mesh_B.vertices) d.points.push_back(kMm * (X_GB * p));
  d.triangles = mesh_B.triangles;
  VtkDataArray pressure = MakeArray("pressure_MPa"), gap = MakeArray("gap_mm"),
               contact = MakeArray("contact", 1, VtkDataArray::Type::kUInt8), force = MakeArray("force_N", 3),
               area_mm2 = MakeArray("area_mm2"), permanent_set = MakeArray("permanent_set_mm");
  for (std::size_t i = 0; i < n; ++i) {
    const double p = area[i] > 0 ? v.normal_force[i] / area[i] : 0.0;
    pressure.values.push_back(p * kMPa);
    gap.values.push_back(v.gap_weight[i] > 0 ? kMm * v.gap_sum[i] / v.gap_weight[i] : kNaN);
    contact.values.push_back(p > 0 ? 1.0 : 0.0);
    force.values.insert(force.values.end(), {v.force_G[i].x(), v.force_G[i].y(), v.force_G[i].z()});
    area_mm2.values.push_back(area[i] * kMm2);
    permanent_set.values.push_back(v.permanent_set[i] * kMm);
  }
  d.point_data = {pressure, gap, contact, force, area_mm2, permanent_set};
  return d;
}

}  // namespace

const char* KneeVtkWriter::PartName(int part) {
  static const char* const kNames[] = {"femur", "insert", "patella", "tissues"};
  return kNames[part];
}

KneeVtkWriter::KneeVtkWriter(const KneeModel& model, std::filesystem::path folder, int every_samples)
    : model_(model), folder_(std::move(folder)), every_samples_(every_samples),
      femur_area_(model.tibiofemoral_contact().master().mesh().CalcVertexAreas()),
      patella_area_(model.implant().patellar_button.contact_surface_G.CalcVertexAreas()) {
  if (every_samples < 1) throw InputError("--vtk-every", std::to_string(every_samples), "must be >= 1");
  std::error_code error;
  std::filesystem::create_directories(folder_, error);
  if (error) throw InputError(folder_.string(), "", "cannot create the VTK folder: " + error.message());
}

std::vector<VtkPolyData> KneeVtkWriter::BuildFrame(const SampleResult& result, const KneeState& state) const {
  const MeshContactPair& tf = model_.tibiofemoral_contact();
  const MeshContactPair& pf = model_.patellofemoral_contact();
  const RigidTransform X_GF = MakeRigidTransform(result.kinematics.R_GF, model_.p_GC());
  const RigidTransform X_GI = MakeRigidTransform(Matrix3::Identity(), result.q.p_GI);
  const RigidTransform& X_GP = result.q.X_GP;

  // Femur: master of the tibio-femoral pair; insert: its nodes. The patello-femoral
  // pair's nodes are on the button (compliant laws) or on the femur (rigid law), the
  // same meshes as the parts' surfaces here.
  const TriangleMesh& femur_F = tf.master().mesh();
  SurfaceValues femur(femur_F.vertex_count()), insert(tf.node_count()), patella(patella_area_.size());
  AddMasterValues(tf, state.tibiofemoral, &femur);
  AddNodeValues(tf, state.tibiofemoral, &insert);
  if (model_.patellofemoral_nodes_on_button()) {
    AddMasterValues(pf, state.patellofemoral, &femur);
    AddNodeValues(pf, state.patellofemoral, &patella);
  } else {
    AddNodeValues(pf, state.patellofemoral, &femur);
    AddMasterValues(pf, state.patellofemoral, &patella);
  }

  std::vector<VtkPolyData> frame(4);
  frame[kFemur] = MakeSurface(femur_F, X_GF, femur_area_, femur);
  frame[kInsert] = MakeSurface(model_.implant().tibial_insert.contact_surface_G, X_GI, tf.node_areas(), insert);
  frame[kPatella] = MakeSurface(model_.button_surface_P(), X_GP, patella_area_, patella);

  // Tendons and ligaments: one line each, from the first body's attachment.
  VtkPolyData& tissues = frame[kTissues];
  VtkDataArray tension = MakeArray("tension_N"), tissue = MakeArray("tissue", 1, VtkDataArray::Type::kInt32);
  auto add_line = [&](const Vector3& p_GA, const Vector3& p_GB, double tension_N, int code) {
    const auto first = std::int32_t(tissues.points.size());
    tissues.points.push_back(kMm * p_GA);
    tissues.points.push_back(kMm * p_GB);
    tissues.lines.push_back({first, first + 1});
    tension.values.push_back(tension_N);
    tissue.values.push_back(code);
  };
  const auto& pt = model_.patellar_tendon_lines();
  for (std::size_t k = 0; k < pt.size(); ++k) {
    const Vector3 a = X_GI * pt[k].p_A, b = X_GP * pt[k].p_B;
    add_line(a, b, model_.patellar_tendon_springs()[k].CalcTension((b - a).norm()), 0);
  }
  // A wrapped quadriceps line: its free segment on the patella is code 1, the arc and
  // the segment to the origin code 4, so that each code's tensions still sum once.
  const auto& quadriceps = model_.quadriceps_lines();
  const double quadriceps_share = result.forces.quadriceps_tension / double(quadriceps.size());
  for (std::size_t k = 0; k < quadriceps.size(); ++k) {
    const TissueLine& line = quadriceps[k];
    const WrappedPath path = model_.CalcQuadricepsPath(int(k), X_GF, X_GP);
    if (!path.wrapped) {
      add_line(X_GF * line.p_A, X_GP * line.p_B, quadriceps_share, 1);
      continue;
    }
    const std::vector<Vector3> points = path.CalcPolyline(model_.quadriceps_wrap(int(k))->Transformed(X_GF),
                                                          X_GF * line.p_A, X_GP * line.p_B, 8);
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
      add_line(points[i], points[i + 1], quadriceps_share, i == 0 ? 1 : 4);
  }
  add_line(X_GF * model_.mcl().p_A, X_GI * model_.mcl().p_B, result.forces.mcl_tension, 2);
  add_line(X_GF * model_.lcl().p_A, X_GI * model_.lcl().p_B, result.forces.lcl_tension, 3);
  tissues.cell_data = {tension, tissue};
  return frame;
}

void KneeVtkWriter::WriteFrame(const SampleResult& result, const KneeState& state,
                               const std::vector<SampleResult>& results) {
  if (!IsFrameSample(result.sample)) return;
  const std::vector<VtkPolyData> frame = BuildFrame(result, state);
  char name[64];
  for (int part = 0; part < 4; ++part) {
    std::snprintf(name, sizeof(name), "%s_%06d.vtp", PartName(part), result.sample);
    WriteVtkPolyData(folder_ / name, frame[part]);
  }
  std::vector<PvdEntry> entries;
  for (const SampleResult& r : results) {
    if (!IsFrameSample(r.sample)) continue;
    // A resumed run lists the frames its first run wrote (if it wrote any).
    std::snprintf(name, sizeof(name), "%s_%06d.vtp", PartName(kFemur), r.sample);
    if (r.sample != result.sample && !std::filesystem::exists(folder_ / name)) continue;
    for (int part = 0; part < 4; ++part) {
      std::snprintf(name, sizeof(name), "%s_%06d.vtp", PartName(part), r.sample);
      entries.push_back({r.time, part, name});
    }
  }
  WritePvdCollection(folder_ / "knee.pvd", entries,
                     "kneesim: parts 0 femur, 1 insert, 2 patella, 3 tissues; points in mm, frame G; "
                     "colour pressure_MPa on the range in pressure_range.json");
}

void KneeVtkWriter::Finish(const std::vector<SampleResult>& results) const {
  // The largest node pressure of any sample, from the reported peaks; the master
  // surfaces' received pressures can exceed it a little where a triangle gathers
  // several nodes, and show in the top colour.
  double peak = 0.0;
  for (const SampleResult& r : results) {
    for (const ContactRegionSummary& region : r.forces.tibial_regions) peak = std::max(peak, region.peak_pressure);
    peak = std::max(peak, r.forces.patellofemoral.peak_pressure);
  }
  char json[160];
  std::snprintf(json, sizeof(json), "{\n  \"pressure_MPa\": [0, %.17g]\n}\n", peak * kMPa);
  WriteFileAtomically(folder_ / "pressure_range.json", json);
  char script[2048];
  std::snprintf(script, sizeof(script),
                "# Opens kneesim's contact-pressure series in ParaView with one colour range for every\n"
                "# frame:  paraview --script=view_in_paraview.py   (from this folder)\n"
                "import os\n"
                "from paraview.simple import *\n"
                "here = os.path.dirname(os.path.abspath(__file__))\n"
                "knee = PVDReader(FileName=os.path.join(here, 'knee.pvd'))\n"
                "view = GetActiveViewOrCreate('RenderView')\n"
                "display = Show(knee, view)\n"
                "ColorBy(display, ('POINTS', 'pressure_MPa'))\n"
                "lut = GetColorTransferFunction('pressure_MPa')\n"
                "lut.AutomaticRescaleRangeMode = 'Never'\n"
                "lut.RescaleTransferFunction(0.0, %.17g)\n"
                "display.SetScalarBarVisibility(view, True)\n"
                "GetAnimationScene().UpdateAnimationUsingDataTimeSteps()\n"
                "ResetCamera()\n"
                "Render()\n",
                peak * kMPa);
  WriteFileAtomically(folder_ / "view_in_paraview.py", script);
}

}  // namespace kneesim
