// The FE contact decks' shared pieces (include/kneesim/fe/contact_block_mesh.h).

#include "kneesim/fe/contact_block_mesh.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/fe/hex_mesh.h"

namespace kneesim::fe {
namespace {

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Coordinates from c - lo to c + hi: uniform size h over [c - min(fine_lo, lo),
// c + min(fine_hi, hi)], graded outside.
std::vector<double> Spread(double c, double fine_lo, double fine_hi, double lo, double hi, double h, double growth,
                           const char* what) {
  const std::vector<double> down = GradedCoordinates(0, lo, std::min(fine_lo, lo), h, growth, what);
  const std::vector<double> up = GradedCoordinates(0, hi, std::min(fine_hi, hi), h, growth, what);
  std::vector<double> xs;
  for (auto it = down.rbegin(); it != down.rend(); ++it) xs.push_back(c - *it);
  for (std::size_t i = 1; i < up.size(); ++i) xs.push_back(c + up[i]);
  return xs;
}

// Whether x is on the block's side of the midline (0.5 mm from it).
bool OnSide(double x, int side) { return side == 0 || (side < 0 ? x <= -0.5e-3 : x >= 0.5e-3); }

// The extent of the possible contact around (cx, cy): the bounding box, relative
// to the centre, of the points within `reach` of it on the block's side where the
// initial gap between the rigid and the compliant surface is below `gap` (sampled
// every 0.25 mm). Returns {left, right, down, up} distances from the centre.
std::array<double, 4> ContactExtent(const HeightField& compliant, const HeightField& rigid, double s, double cx,
                                    double cy, double reach, double gap, int side, double midline) {
  std::array<double, 4> e{0, 0, 0, 0};
  const double step = 0.25e-3;
  const int n = static_cast<int>(reach / step);
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double x = cx + i * step, y = cy + j * step;
      if (!OnSide(x - midline, side)) continue;
      const std::optional<double> zi = compliant.SmoothAt(x, y, s);
      if (!zi) continue;
      const std::optional<double> zf = rigid.SmoothAt(x, y, s);
      if (!zf || *zf - *zi >= gap) continue;
      e[0] = std::max(e[0], cx - x);
      e[1] = std::max(e[1], x - cx);
      e[2] = std::max(e[2], cy - y);
      e[3] = std::max(e[3], y - cy);
    }
  return e;
}

// Shrinks the rectangle [x0, x1] x [y0, y1] side by side (0.5 mm steps) until
// `ok` holds along all four edges (sampled every 0.25 mm).
void FitRectangle(const std::function<bool(double, double)>& ok, double* x0, double* x1, double* y0, double* y1,
                  const Eigen::Vector2d* farthest_from = nullptr) {
  const double step = 0.5e-3, sample = 0.25e-3;
  auto covered = [&](double ax, double ay, double bx, double by) {
    const double len = std::hypot(bx - ax, by - ay);
    const int n = static_cast<int>(len / sample) + 1;
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      if (!ok(ax + u * (bx - ax), ay + u * (by - ay))) return false;
    }
    return true;
  };
  for (int it = 0; it < 400 && *x1 - *x0 > 2 * step && *y1 - *y0 > 2 * step; ++it) {
    if (farthest_from) {
      // Only the failing side farthest from the centre moves.
      const Eigen::Vector2d& c = *farthest_from;
      const bool fail[4] = {!covered(*x0, *y0, *x0, *y1), !covered(*x1, *y0, *x1, *y1), !covered(*x0, *y0, *x1, *y0),
                            !covered(*x0, *y1, *x1, *y1)};
      const double dist[4] = {c.x() - *x0, *x1 - c.x(), c.y() - *y0, *y1 - c.y()};
      int pick = -1;
      for (int k = 0; k < 4; ++k)
        if (fail[k] && (pick < 0 || dist[k] > dist[pick])) pick = k;
      if (pick < 0) return;
      if (pick == 0) *x0 += step;
      if (pick == 1) *x1 -= step;
      if (pick == 2) *y0 += step;
      if (pick == 3) *y1 -= step;
      continue;
    }
    bool changed = false;
    if (!covered(*x0, *y0, *x0, *y1)) *x0 += step, changed = true;
    if (!covered(*x1, *y0, *x1, *y1)) *x1 -= step, changed = true;
    if (!covered(*x0, *y0, *x1, *y0)) *y0 += step, changed = true;
    if (!covered(*x0, *y1, *x1, *y1)) *y1 -= step, changed = true;
    if (!changed) return;
  }
}

double Height(const HeightField& f, double x, double y, double s, const std::string& src, const std::string& what) {
  const std::optional<double> z = f.SmoothAt(x, y, s);
  if (!z) {
    throw InputError(src, what,
                     "the FE block reaches beyond the surface at x = " + Str(x / units::kMillimetre) +
                         " mm, y = " + Str(y / units::kMillimetre) + " mm (in the deck's frame); try a smaller margin");
  }
  return *z;
}

}  // namespace

HeightField::HeightField(const TriangleMesh& mesh, bool highest) : mesh_(mesh), highest_(highest) {
  lo_ = Eigen::Vector2d::Constant(1e30);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-1e30);
  for (const auto& v : mesh.vertices) {
    lo_ = lo_.cwiseMin(v.head<2>());
    hi = hi.cwiseMax(v.head<2>());
  }
  cell_ = 2e-3;
  nx_ = static_cast<int>((hi.x() - lo_.x()) / cell_) + 1;
  ny_ = static_cast<int>((hi.y() - lo_.y()) / cell_) + 1;
  buckets_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Eigen::Vector2d a = Eigen::Vector2d::Constant(1e30), b = Eigen::Vector2d::Constant(-1e30);
    for (int c = 0; c < 3; ++c) {
      a = a.cwiseMin(mesh.vertex(static_cast<std::int32_t>(t), c).head<2>());
      b = b.cwiseMax(mesh.vertex(static_cast<std::int32_t>(t), c).head<2>());
    }
    const int i0 = Cell(a.x(), lo_.x(), nx_), i1 = Cell(b.x(), lo_.x(), nx_);
    const int j0 = Cell(a.y(), lo_.y(), ny_), j1 = Cell(b.y(), lo_.y(), ny_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) buckets_[static_cast<std::size_t>(j) * nx_ + i].push_back(t);
  }
}

int HeightField::Cell(double v, double lo, int n) const {
  return std::clamp(static_cast<int>((v - lo) / cell_), 0, n - 1);
}

std::optional<double> HeightField::At(double x, double y) const {
  const double fx = (x - lo_.x()) / cell_, fy = (y - lo_.y()) / cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return std::nullopt;
  std::optional<double> z;
  for (std::size_t t : buckets_[static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx)]) {
    const auto& p0 = mesh_.vertex(static_cast<std::int32_t>(t), 0);
    const auto& p1 = mesh_.vertex(static_cast<std::int32_t>(t), 1);
    const auto& p2 = mesh_.vertex(static_cast<std::int32_t>(t), 2);
    // Barycentric coordinates of (x, y) in the triangle's xy projection.
    const double d = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
    if (std::abs(d) < 1e-18) continue;
    const double l1 = ((x - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (y - p0.y())) / d;
    const double l2 = ((p1.x() - p0.x()) * (y - p0.y()) - (x - p0.x()) * (p1.y() - p0.y())) / d;
    const double l0 = 1 - l1 - l2;
    const double tol = -1e-9;
    if (l0 < tol || l1 < tol || l2 < tol) continue;
    const double zt = l0 * p0.z() + l1 * p1.z() + l2 * p2.z();
    if (!z || (highest_ ? zt > *z : zt < *z)) z = zt;
  }
  return z;
}

std::optional<double> HeightField::SmoothAt(double x, double y, double s) const {
  const std::optional<double> centre = At(x, y);
  if (!centre) return std::nullopt;
  if (!(s > 0)) return centre;
  double sum = 4 * *centre, weight = 4;
  const int pairs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (const auto& d : pairs) {
    const std::optional<double> a = At(x + d[0] * s, y + d[1] * s);
    const std::optional<double> b = At(x - d[0] * s, y - d[1] * s);
    if (!a || !b) continue;
    const double w = (d[0] == 0 || d[1] == 0) ? 2 : 1;
    sum += w * (*a + *b);
    weight += 2 * w;
  }
  return sum / weight;
}

ContactBlockLayout AppendContactBlock(CalculixDeck* deck, const HeightField& compliant, const HeightField& rigid,
                                      const ContactBlockSpec& t, const ContactBlockOptions& o, const std::string& src) {
  const double h = o.element_size_m, mm = units::kMillimetre;
  ContactBlockLayout lay;
  const double r = std::sqrt(std::max(t.area_m2, 0.0) / units::kPi);
  const double cx = t.centre.x(), cy = t.centre.y();
  // The fine zone: at least 1.25 r + 1 mm each way, and wide enough for every
  // point whose initial gap is below kContactGap (plus 1 mm): in flexion the
  // contact is a band across the condyle (24 x 5 mm at 95 deg), not the disc r
  // assumes, and a cap that ends inside it loads its edge. Only points whose
  // initial gap is below the femur's descent from kneesim's pose can touch
  // (0.02-0.07 mm measured); kContactGap is three times the largest.
  constexpr double kContactGap = 0.2e-3, kContactReach = 25e-3;
  std::array<double, 4> fine =
      ContactExtent(compliant, rigid, o.smoothing_m, cx, cy, kContactReach, kContactGap, t.side, t.midline_x_m);
  for (double& f : fine) f = std::max(f + 1 * mm, 1.25 * r + 1 * mm);
  // The block: the fine zone plus the margin around the centre of pressure, cut
  // at the compliant surface's edge and short of the midline.
  double x0 = cx - fine[0] - o.margin_m, x1 = cx + fine[1] + o.margin_m;
  double y0 = cy - fine[2] - o.margin_m, y1 = cy + fine[3] + o.margin_m;
  if (t.side < 0) x1 = std::min(x1, t.midline_x_m - 0.5 * mm);
  if (t.side > 0) x0 = std::max(x0, t.midline_x_m + 0.5 * mm);
  auto base_at = [&](double x, double y) { return t.base_z_m + t.base_slope.x() * x + t.base_slope.y() * y; };
  FitRectangle(
      [&](double x, double y) {
        const std::optional<double> z = compliant.SmoothAt(x, y, o.smoothing_m);
        return z && *z - base_at(x, y) >= t.min_thickness_m;
      },
      &x0, &x1, &y0, &y1, t.fit_farthest_side_first ? &t.centre : nullptr);
  if (!(x0 < cx - 2 * h && x1 > cx + 2 * h && y0 < cy - 2 * h && y1 > cy + 2 * h))
    throw InputError(src, t.name, "the centre of pressure lies within 2 h of the articular surface's edge");
  const auto xs = Spread(cx, fine[0], fine[1], cx - x0, x1 - cx, h, o.growth, "contact block x");
  const auto ys = Spread(cy, fine[2], fine[3], cy - y0, y1 - cy, h, o.growth, "contact block y");
  // Through the thickness: size h over the top r (at least 2 h), growing to the base.
  const double z_top_ref = Height(compliant, cx, cy, o.smoothing_m, src, t.name + " compliant surface");
  const double thick = z_top_ref - base_at(cx, cy);
  if (!(thick > 2 * h))
    throw InputError(src, t.name, "the part is " + Str(thick / mm) + " mm thick at the centre of pressure, below 2 h");
  lay.thickness_m = thick;
  const std::vector<double> depth =
      GradedCoordinates(0, thick, std::min(std::max(r, 2 * h), thick), h, o.growth, "contact block z");
  std::vector<double> ts;  // t in [0, 1], 1 at the surface
  for (auto it = depth.rbegin(); it != depth.rend(); ++it) ts.push_back(1 - *it / thick);
  const std::string block_what = t.name + " compliant surface";
  const HexMesh block = BuildHexGrid(xs, ys, ts, [&](const Eigen::Vector3d& p) {
    const double zs = Height(compliant, p.x(), p.y(), o.smoothing_m, src, block_what);
    const double zb = base_at(p.x(), p.y());
    if (!(zs > zb))
      throw InputError(src, t.name, "the base plane is not below the surface at x = " + Str(p.x() / mm) +
                                        " mm, y = " + Str(p.y() / mm) + " mm (in the block's frame)");
    return Eigen::Vector3d(p.x(), p.y(), zb + p.z() * (zs - zb));
  });
  const std::size_t nodes_before = deck->nodes.size();
  const FeMeshOffsets bo = AppendHexMesh(*deck, block, t.block_set);
  lay.first_element = bo.first_element;
  lay.element_count = block.elements.size();
  for (std::size_t n : block.NodesOnSide(BlockSide::kZMin)) lay.base_nodes.push_back(n + bo.first_node);
  FeSurface top{t.slave, block.FacesOnSide(BlockSide::kZMax)};
  for (auto& f : top.faces) f.element += bo.first_element;
  deck->surfaces.push_back(top);
  deck->sections.push_back({t.block_set, "PE"});

  // The cap: its lower face on the rigid surface, 1 mm thick, over the fine zone
  // plus 1.5 mm, within the block and the rigid surface.
  double u0 = std::max(x0, cx - fine[0] - 1.5 * mm), u1 = std::min(x1, cx + fine[1] + 1.5 * mm);
  double v0 = std::max(y0, cy - fine[2] - 1.5 * mm), v1 = std::min(y1, cy + fine[3] + 1.5 * mm);
  // The cap ends where the rigid surface does, and where the line leaves it: past a
  // condyle's edge (at the notch, or behind the posterior condyle in deep flexion)
  // the lowest crossing jumps to another part of the component, tens of mm up (60 mm
  // at 95 deg on kneesim-uc-size4), and a cap face spanning that jump would cut
  // through the block. A gap above kMaxCapGap is no surface this contact can reach.
  constexpr double kMaxCapGap = 2e-3;
  FitRectangle(
      [&](double x, double y) {
        const std::optional<double> zf = rigid.SmoothAt(x, y, o.smoothing_m);
        const std::optional<double> zi = compliant.SmoothAt(x, y, o.smoothing_m);
        return zf && zi && *zf - *zi < kMaxCapGap;
      },
      &u0, &u1, &v0, &v1, t.fit_farthest_side_first ? &t.centre : nullptr);
  if (!(u0 < cx - 2 * h && u1 > cx + 2 * h && v0 < cy - 2 * h && v1 > cy + 2 * h))
    throw InputError(src, t.name, "the rigid surface ends within 2 h of the centre of pressure");
  const auto us = Spread(cx, 1.0, 1.0, cx - u0, u1 - cx, 0.5 * h, o.growth, "contact cap x");
  const auto vs = Spread(cy, 1.0, 1.0, cy - v0, v1 - cy, 0.5 * h, o.growth, "contact cap y");
  lay.cap_rectangle = {u0, u1, v0, v1};
  const std::string rigid_what = t.name + " rigid surface";
  const HexMesh cap = BuildHexGrid(us, vs, {0.0, 1.0}, [&](const Eigen::Vector3d& p) {
    const double zf = Height(rigid, p.x(), p.y(), o.smoothing_m, src, rigid_what);
    return Eigen::Vector3d(p.x(), p.y(), zf + p.z() * 1 * mm);
  });
  const FeMeshOffsets co = AppendHexMesh(*deck, cap, t.cap_set);
  for (std::size_t i = 0; i < cap.nodes.size(); ++i) lay.cap_nodes.push_back(co.first_node + i);
  FeSurface face{t.master, cap.FacesOnSide(BlockSide::kZMin)};
  for (auto& f : face.faces) f.element += co.first_element;
  deck->surfaces.push_back(face);
  deck->sections.push_back({t.cap_set, "CAP"});
  deck->contacts.push_back({t.pair, t.slave, t.master, o.penalty_Pa_per_m, 0, 0});
  for (std::size_t n = nodes_before; n < deck->nodes.size(); ++n) deck->nodes[n] = t.X_deck_block * deck->nodes[n];
  lay.X_deck_block = t.X_deck_block;
  return lay;
}

std::size_t FinishRigidCapDeck(CalculixDeck* deck, const std::vector<std::size_t>& base,
                               const std::vector<std::size_t>& cap_nodes, const RigidCapLoad& load) {
  if (cap_nodes.empty()) throw InputError("FinishRigidCapDeck", "cap_nodes", "no cap in the deck");
  const std::size_t ref = cap_nodes.front();
  deck->node_sets.push_back({"BASE", base});
  deck->node_sets.push_back({"FEMUR", std::vector<std::size_t>(cap_nodes.begin() + 1, cap_nodes.end())});
  deck->node_sets.push_back({"FEMURREF", {ref}});
  FeMaterial pe{"PE", load.youngs_modulus_Pa, load.poisson_ratio, {}};
  if (load.yield_stress_Pa > 0)
    pe.plastic = {{load.yield_stress_Pa, 0.0}, {load.yield_stress_Pa + load.hardening_modulus_Pa * 1.0, 1.0}};
  deck->materials = {pe,
                     // The cap's nodes are all constrained: its material never enters the answer.
                     {"CAP", 1000 * load.youngs_modulus_Pa, 0.3, {}}};
  deck->fixed = {{"BASE", 1, 3, 0}, {"FEMUR", 1, 2, 0}, {"FEMURREF", 1, 2, 0}};
  deck->ties = {{"FEMUR", ref, 3}};
  deck->step.nonlinear_geometry = false;
  if (load.yield_stress_Pa > 0) {
    // Plastic flow follows the load path: apply the force in equal increments.
    const double inc = 1.0 / load.plastic_increments;
    deck->step.initial_increment = inc;
    deck->step.maximum_increment = inc;
  } else {
    deck->step.initial_increment = 1.0;
    deck->step.maximum_increment = 1.0;
  }
  deck->step.minimum_increment = 1e-4;
  deck->step.forces = {{ref, 3, -load.force_z_N}};
  deck->step.reaction_total_nsets = {"BASE"};
  deck->step.displacement_nsets = {"FEMURREF"};
  return ref;
}

ContactPairFe ReadContactPair(const DatTimeBlock& last, const CalculixDeck& deck, const ContactBlockLayout& lay,
                              const std::string& slave) {
  ContactPairFe fc;
  const DatContactStatistics* s = last.FindContact(slave);
  if (!s) return fc;  // printed only when the pair is in contact
  fc.in_contact = true;
  fc.force_N = s->force_N;
  fc.centre = s->centre_m.head<2>();
  fc.area_m2 = s->area_m2;
  // The block's elements are the deck's [first_element, + element_count); the slave
  // faces are their tops (S2, nodes 5-8 and 13-16).
  const auto& rect = lay.cap_rectangle;
  const FeElementBlock* block = nullptr;
  std::size_t first = 0;
  for (const auto& b : deck.element_blocks) {
    if (first == lay.first_element) block = &b;
    first += b.connectivity.size();
  }
  fc.cap_edge_margin_m = 1e30;
  for (const auto& p : last.contact_stresses) {
    const std::size_t e = p.element_or_node - 1;  // 1-based in the file
    if (e < lay.first_element || e >= lay.first_element + lay.element_count) continue;
    fc.peak_pressure_Pa = std::max(fc.peak_pressure_Pa, p.pressure_Pa);
    if (!(p.pressure_Pa > 0) || !block) continue;
    const auto& nodes = block->connectivity[e - lay.first_element];
    for (int k : {4, 5, 6, 7, 12, 13, 14, 15}) {
      const Eigen::Vector3d x = lay.X_deck_block.inverse() * deck.nodes[nodes[static_cast<std::size_t>(k)]];
      fc.cap_edge_margin_m =
          std::min({fc.cap_edge_margin_m, x.x() - rect[0], rect[1] - x.x(), x.y() - rect[2], rect[3] - x.y()});
    }
  }
  return fc;
}

}  // namespace kneesim::fe
