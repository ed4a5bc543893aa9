// The FE reference at one knee pose (include/kneesim/fe/knee_pose_check.h).

#include "kneesim/fe/knee_pose_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/fe/calculix_dat_reader.h"
#include "kneesim/fe/calculix_runner.h"
#include "kneesim/fe/contact_block_mesh.h"

namespace kneesim::fe {
namespace detail {

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace detail

KneePoseInput MakeKneePoseInput(const ImplantDescription& implant, const ResultsTable& table, std::size_t row) {
  auto at = [&](const std::string& column) { return table.rows.at(row)[table.FindColumn(column)]; };
  const double mm = units::kMillimetre;
  Matrix3 R_GF;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_GF(i, j) = at("R_GF_" + std::to_string(i + 1) + std::to_string(j + 1));
  const Vector3 p_GI(at("p_GI_x_mm") * mm, at("p_GI_y_mm") * mm, at("p_GI_z_mm") * mm);
  const Vector3& p_GC = implant.landmarks.p_GC;
  KneePoseInput in;
  in.insert_surface_I = implant.tibial_insert.contact_surface_G;
  in.femur_surface_I = implant.femoral_component.contact_surface_G;
  for (auto& v : in.femur_surface_I.vertices) v = R_GF * (v - p_GC) + p_GC - p_GI;
  // The insert's base: the lowest point of its closed body mesh (a flat base plane
  // on the built-in implants).
  if (implant.tibial_insert.body_G.vertices.empty())
    throw InputError(implant.source, "tibial_insert", "has no body mesh: no base plane for the FE layer");
  in.insert_base_z_m = implant.tibial_insert.body_G.vertices[0].z();
  for (const auto& v : implant.tibial_insert.body_G.vertices) in.insert_base_z_m = std::min(in.insert_base_z_m, v.z());
  in.force_z_N = at("contact_z_N");
  const char* names[2] = {"medial", "lateral"};
  for (int c = 0; c < 2; ++c) {
    const std::string n = names[c];
    in.compartments[c] = {n, at(n + "_force_N"), {at(n + "_cop_x_mm") * mm, at(n + "_cop_y_mm") * mm},
                          at(n + "_area_mm2") * mm * mm};
  }
  return in;
}

double CalcMatchingHardeningModulus(double youngs_modulus_Pa, double hardening_ratio) {
  if (!(youngs_modulus_Pa > 0) || !(hardening_ratio >= 0 && hardening_ratio < 1))
    throw InputError("CalcMatchingHardeningModulus", "hardening_ratio",
                     "needs E > 0 and 0 <= r < 1, got E = " + detail::Str(youngs_modulus_Pa) +
                         " Pa, r = " + detail::Str(hardening_ratio));
  return hardening_ratio * youngs_modulus_Pa / (1 - hardening_ratio);
}

ContactBlockOptions KneePoseOptions::block() const {
  return {element_size_m, growth, margin_m, smoothing_m, penalty_Pa_per_m};
}

CalculixDeck BuildKneePoseDeck(const KneePoseInput& in, const KneePoseOptions& o, KneePoseLayout* layout) {
  using detail::Str;
  const char* src = "BuildKneePoseDeck";
  if (!(o.element_size_m > 0)) throw InputError(src, "element_size_m", "must be positive, got " + Str(o.element_size_m));
  if (!(o.margin_m > 0)) throw InputError(src, "margin_m", "must be positive, got " + Str(o.margin_m));
  if (!(o.penalty_Pa_per_m > 0)) throw InputError(src, "penalty_Pa_per_m", "must be positive");
  if (o.yield_stress_Pa < 0 || !(o.hardening_modulus_Pa >= 0) || o.plastic_increments < 1)
    throw InputError(src, "yield_stress_Pa", "the plastic law needs yield >= 0, H >= 0 and at least one increment");
  if (!(in.force_z_N > 0)) throw InputError(src, "force_z_N", "must be a compression (> 0), got " + Str(in.force_z_N));
  const HeightField insert(in.insert_surface_I, /*highest=*/true);
  const HeightField femur(in.femur_surface_I, /*highest=*/false);
  const double h = o.element_size_m, mm = units::kMillimetre;

  CalculixDeck deck;
  deck.title = "kneesim FE reference: tibio-femoral contact at one solved pose, h = " + Str(h / mm) + " mm";
  KneePoseLayout lay;
  std::vector<std::size_t> base, cap_nodes;
  const char* slave_names[2] = {"INSMED", "INSLAT"};
  const char* master_names[2] = {"FEMMED", "FEMLAT"};
  bool any = false;
  for (int c = 0; c < 2; ++c) {
    const KneeCompartmentTarget& t = in.compartments[c];
    if (!(t.force_N > 0)) continue;
    any = true;
    // One block per compartment, short of the midline x = 0 (the other's block).
    ContactBlockSpec spec;
    spec.name = t.name;
    spec.centre = t.cop_I;
    spec.area_m2 = t.area_m2;
    spec.base_z_m = in.insert_base_z_m;
    spec.side = t.cop_I.x() < 0 ? -1 : 1;
    spec.block_set = c == 0 ? "INSERTMED" : "INSERTLAT";
    spec.cap_set = c == 0 ? "FEMURMED" : "FEMURLAT";
    spec.slave = slave_names[c];
    spec.master = master_names[c];
    spec.pair = c == 0 ? "CMED" : "CLAT";
    const ContactBlockLayout b = AppendContactBlock(&deck, insert, femur, spec, o.block(), src);
    lay.blocks[c] = b;
    lay.first_element[c] = b.first_element;
    lay.element_count[c] = b.element_count;
    lay.cap_rectangle[c] = b.cap_rectangle;
    base.insert(base.end(), b.base_nodes.begin(), b.base_nodes.end());
    cap_nodes.insert(cap_nodes.end(), b.cap_nodes.begin(), b.cap_nodes.end());
  }
  if (!any) throw InputError(src, "compartments", "neither compartment carries force");
  RigidCapLoad load;
  load.youngs_modulus_Pa = o.youngs_modulus_Pa;
  load.poisson_ratio = o.poisson_ratio;
  load.yield_stress_Pa = o.yield_stress_Pa;
  load.hardening_modulus_Pa = o.hardening_modulus_Pa;
  load.plastic_increments = o.plastic_increments;
  load.force_z_N = in.force_z_N;
  lay.reference_node = FinishRigidCapDeck(&deck, base, cap_nodes, load);
  if (layout) *layout = lay;
  return deck;
}

KneePoseFeResult RunKneePoseCheck(const KneePoseInput& input, const KneePoseOptions& options,
                                  const std::filesystem::path& work_dir) {
  using detail::Str;
  KneePoseFeResult r;
  KneePoseLayout lay;
  const CalculixDeck deck = BuildKneePoseDeck(input, options, &lay);
  r.elements = deck.ElementCount();
  r.nodes = deck.nodes.size();
  const FinishedCalculixRun finished = RunCalculixToEnd(deck, work_dir, "knee.inp", "knee pose");
  const CalculixRun& run = finished.run;
  r.deck = finished.deck;
  r.wall_time_s = run.wall_time_s;
  const DatTimeBlock& last = finished.dat.times.back();
  const DatSetTotal* reaction = last.FindReaction("BASE");
  if (!reaction || last.displacements.size() != 1)
    throw InputError(run.dat.string(), "time " + Str(last.time), "no BASE reaction or FEMURREF displacement");
  r.base_reaction_z_N = reaction->force_N.z();
  r.femur_descent_m = -last.displacements[0].u_m.z();
  const char* slaves[2] = {"INSMED", "INSLAT"};
  for (int c = 0; c < 2; ++c) {
    KneeCompartmentFe& fc = r.compartments[c];
    if (!(input.compartments[c].force_N > 0)) continue;
    fc.modelled = true;
    fc.elements = lay.element_count[c];
    const ContactPairFe p = ReadContactPair(last, deck, lay.blocks[c], slaves[c]);
    if (!p.in_contact) continue;
    // The slave (insert) is pushed down: its total surface force points along -z.
    fc.force_N = p.force_N.norm();
    fc.force_z_N = -p.force_N.z();
    fc.centre_I = p.centre;
    fc.area_m2 = p.area_m2;
    fc.peak_pressure_Pa = p.peak_pressure_Pa;
    fc.cap_edge_margin_m = p.cap_edge_margin_m;
    r.force_z_N += fc.force_z_N;
  }
  return r;
}

}  // namespace kneesim::fe
