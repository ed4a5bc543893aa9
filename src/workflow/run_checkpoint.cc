#include "kneesim/workflow/run_checkpoint.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>

#include "kneesim/common/error.h"
#include "kneesim/common/hash.h"
#include "kneesim/output/run_summary.h"

namespace kneesim {
namespace detail {

// One list of fields serves writing and reading: Visit(archive, object) names every
// field once, and the archive either appends its bytes or fills it from the file.
// The static_asserts below fire when a struct gains a field, so that it is not
// silently left out of the checkpoint (the resume test would only catch fields that
// change the outputs).
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(KneeConfiguration) == 192, "KneeConfiguration changed: update Visit()");
static_assert(sizeof(MeshContactState) == 704, "MeshContactState changed: update Visit()");
static_assert(sizeof(KneeVelocity) == 88, "KneeVelocity changed: update Visit()");
static_assert(sizeof(KneeState) == 2080, "KneeState changed: update Visit()");
static_assert(sizeof(ContactRegionSummary) == 88, "ContactRegionSummary changed: update Visit()");
static_assert(sizeof(KneeForces) == 304, "KneeForces changed: update Visit()");
static_assert(sizeof(LoadSplit) == 120, "LoadSplit changed: update Visit()");
static_assert(sizeof(SampleKinematics) == 240, "SampleKinematics changed: update Visit()");
static_assert(sizeof(SolverDiagnostics) == 48, "SolverDiagnostics changed: update Visit()");
static_assert(sizeof(SampleResult) == 992, "SampleResult changed: update Visit()");
#endif

class ArchiveWriter {
 public:
  static constexpr bool kReading = false;
  template <class T>
  void Raw(T* values, std::size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    bytes_.append(reinterpret_cast<const char*>(values), count * sizeof(T));
  }
  void Size(std::size_t* n) {
    std::uint64_t v = *n;
    Raw(&v, 1);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ArchiveReader {
 public:
  static constexpr bool kReading = true;
  ArchiveReader(const std::string& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}
  template <class T>
  void Raw(T* values, std::size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    const std::size_t n = count * sizeof(T);
    if (n > bytes_.size() - offset_) Fail("ends early");
    std::memcpy(values, bytes_.data() + offset_, n);
    offset_ += n;
  }
  void Size(std::size_t* n) {
    std::uint64_t v = 0;
    Raw(&v, 1);
    // No vector in a checkpoint comes near 2^32 elements; more means damage.
    if (v > (std::uint64_t(1) << 32)) Fail("holds an impossible length " + std::to_string(v));
    *n = std::size_t(v);
  }
  bool AtEnd() const { return offset_ == bytes_.size(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_, "byte " + std::to_string(offset_), "checkpoint " + what + ": the file is damaged");
  }

 private:
  const std::string& bytes_;
  std::string path_;
  std::size_t offset_ = 0;
};

template <class A>
void Visit(A& a, double& x) { a.Raw(&x, 1); }
template <class A>
void Visit(A& a, int& x) { a.Raw(&x, 1); }
template <class A>
void Visit(A& a, std::int64_t& x) { a.Raw(&x, 1); }
template <class A>
void Visit(A& a, bool& x) {
  std::uint8_t v = x ? 1 : 0;
  a.Raw(&v, 1);
  x = v != 0;
}
template <class A>
void Visit(A& a, char& x) { a.Raw(&x, 1); }
template <class A, int R, int C>
void Visit(A& a, Eigen::Matrix<double, R, C>& m) { a.Raw(m.data(), std::size_t(R * C)); }
template <class A>
void Visit(A& a, RigidTransform& X) { a.Raw(X.matrix().data(), 16); }
template <class A>
void Visit(A& a, std::string& s) {
  std::size_t n = s.size();
  a.Size(&n);
  if constexpr (A::kReading) s.resize(n);
  a.Raw(s.data(), n);
}
template <class A, class T>
void Visit(A& a, std::vector<T>& v) {
  std::size_t n = v.size();
  a.Size(&n);
  if constexpr (A::kReading) v.resize(n);
  if constexpr (std::is_arithmetic_v<T>) {
    a.Raw(v.data(), n);
  } else {
    for (T& x : v) Visit(a, x);
  }
}

template <class A>
void Visit(A& a, KneeConfiguration& q) {
  Visit(a, q.flexion), Visit(a, q.phi), Visit(a, q.psi), Visit(a, q.p_GI), Visit(a, q.X_GP);
  Visit(a, q.quadriceps_tension);
}
template <class A>
void Visit(A& a, ProximityCounters& c) {
  Visit(a, c.local_queries), Visit(a, c.walk_steps), Visit(a, c.global_queries);
}
template <class A>
void Visit(A& a, MeshContactState& s) {
  Visit(a, s.hint_triangle), Visit(a, s.clearance), Visit(a, s.last_query_y_A);
  Visit(a, s.multiplier), Visit(a, s.penalty_scale), Visit(a, s.max_multiplier), Visit(a, s.cluster_far);
  Visit(a, s.cluster_culled_X_AB), Visit(a, s.cluster_spare_motion);
  Visit(a, s.last_X_AB), Visit(a, s.slip_anchor_A), Visit(a, s.anchor_kept), Visit(a, s.kept_anchor_nodes);
  Visit(a, s.committed_X_AB);
  Visit(a, s.has_committed);
  Visit(a, s.y_A), Visit(a, s.gap), Visit(a, s.pressure), Visit(a, s.slip_t_A), Visit(a, s.force_B_W);
  Visit(a, s.pressed_nodes), Visit(a, s.counters);
}
template <class A>
void Visit(A& a, KneeVelocity& v) {
  Visit(a, v.psi_rate), Visit(a, v.phi_rate), Visit(a, v.v_GI), Visit(a, v.v_GP), Visit(a, v.w_GP);
}
template <class A>
void Visit(A& a, KneeState& s) {
  Visit(a, s.q), Visit(a, s.velocity), Visit(a, s.q_before), Visit(a, s.tibiofemoral), Visit(a, s.patellofemoral);
  Visit(a, s.mcl_reference_length), Visit(a, s.lcl_reference_length), Visit(a, s.collaterals_calibrated);
  Visit(a, s.f_collaterals_on_insert), Visit(a, s.pt_direction), Visit(a, s.solved_samples);
  Visit(a, s.R_FP_reference), Visit(a, s.p_FP_reference), Visit(a, s.kinematic_reference_set);
}
template <class A>
void Visit(A& a, ContactRegionSummary& r) {
  Visit(a, r.f_B_W), Visit(a, r.normal_force), Visit(a, r.area), Visit(a, r.peak_pressure);
  Visit(a, r.p_WCoP), Visit(a, r.max_penetration), Visit(a, r.active_nodes);
}
template <class A>
void Visit(A& a, KneeForces& f) {
  Visit(a, f.f_contact_on_femur), Visit(a, f.m_contact_on_femur_O), Visit(a, f.tibial_regions);
  Visit(a, f.patellofemoral), Visit(a, f.patellar_tendon_tension), Visit(a, f.f_patellar_tendon_on_insert);
  Visit(a, f.mcl_tension), Visit(a, f.lcl_tension), Visit(a, f.f_mcl_on_insert), Visit(a, f.f_lcl_on_insert);
  Visit(a, f.mcl_length), Visit(a, f.lcl_length), Visit(a, f.quadriceps_tension);
  Visit(a, f.f_quadriceps_wrap_on_femur);
}
template <class A>
void Visit(A& a, LoadSplit& s) {
  Visit(a, s.f_B), Visit(a, s.f_ground), Visit(a, s.f_collaterals), Visit(a, s.f_tendon_target);
  Visit(a, s.tendon_tension_target), Visit(a, s.f_residual), Visit(a, s.tendon_clamped);
}
template <class A>
void Visit(A& a, SampleKinematics& k) {
  Visit(a, k.femoral_ap), Visit(a, k.femoral_rotation), Visit(a, k.varus_valgus);
  Visit(a, k.medial_lowest_point_ap), Visit(a, k.lateral_lowest_point_ap), Visit(a, k.patella_shift);
  Visit(a, k.patella_flexion), Visit(a, k.patella_spin), Visit(a, k.patella_tilt), Visit(a, k.R_FP);
  Visit(a, k.p_FP), Visit(a, k.R_GF);
}
template <class A>
void Visit(A& a, SolverDiagnostics& d) {
  Visit(a, d.newton_iterations), Visit(a, d.multiplier_updates), Visit(a, d.split_iterations);
  Visit(a, d.residual), Visit(a, d.max_penetration), Visit(a, d.wall_time), Visit(a, d.substeps);
  Visit(a, d.shooting_passes);
}
template <class A>
void Visit(A& a, SampleResult& r) {
  Visit(a, r.sample), Visit(a, r.time), Visit(a, r.flexion), Visit(a, r.f_B), Visit(a, r.m_B);
  Visit(a, r.has_measured_moments), Visit(a, r.split), Visit(a, r.forces), Visit(a, r.q);
  Visit(a, r.kinematics), Visit(a, r.diagnostics);
}
template <class A>
void Visit(A& a, RunCheckpoint& c) {
  Visit(a, c.run_key), Visit(a, c.results), Visit(a, c.state);
}

// Header: magic, format version, then the sizes of the number types (a checkpoint
// from another kind of machine is refused rather than misread).
constexpr char kMagic[8] = {'K', 'N', 'S', 'M', 'C', 'K', 'P', 'T'};
// 2: the quadriceps wrap force; 3: the start predictor; 4: velocities; 5: word checksum;
// 6: the contact clusters' culled poses; 7: friction anchors kept only in contact
constexpr std::uint32_t kFormatVersion = 9;
constexpr std::uint8_t kTypeSizes[4] = {sizeof(double), sizeof(int), sizeof(std::size_t), sizeof(void*)};

}  // namespace detail

void WriteRunCheckpoint(const std::filesystem::path& path, const RunCheckpoint& checkpoint) {
  detail::ArchiveWriter payload;
  detail::Visit(payload, const_cast<RunCheckpoint&>(checkpoint));  // the writer only reads
  std::string file(detail::kMagic, sizeof(detail::kMagic));
  detail::ArchiveWriter header;
  std::uint32_t version = detail::kFormatVersion;
  header.Raw(&version, 1);
  std::uint8_t sizes[4];
  std::memcpy(sizes, detail::kTypeSizes, 4);
  header.Raw(sizes, 4);
  std::uint64_t length = payload.bytes().size(), hash = CalcWordChecksum64(payload.bytes());
  header.Raw(&length, 1);
  header.Raw(&hash, 1);
  file += header.bytes();
  file += payload.bytes();
  WriteFileAtomically(path, file);
}

RunCheckpoint ReadRunCheckpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "no checkpoint to resume from (cannot open the file)");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kHeader = sizeof(detail::kMagic) + 4 + 4 + 8 + 8;
  if (file.size() < kHeader || std::memcmp(file.data(), detail::kMagic, sizeof(detail::kMagic)) != 0)
    throw InputError(path.string(), "", "not a kneesim checkpoint (" + std::to_string(file.size()) + " bytes, no KNSMCKPT header)");
  std::uint32_t version = 0;
  std::uint8_t sizes[4];
  std::uint64_t length = 0, hash = 0;
  std::size_t at = sizeof(detail::kMagic);
  std::memcpy(&version, file.data() + at, 4), at += 4;
  std::memcpy(sizes, file.data() + at, 4), at += 4;
  std::memcpy(&length, file.data() + at, 8), at += 8;
  std::memcpy(&hash, file.data() + at, 8), at += 8;
  if (version != detail::kFormatVersion)
    throw InputError(path.string(), "header", "checkpoint format version " + std::to_string(version) +
                                                  ", this kneesim reads version " + std::to_string(detail::kFormatVersion));
  if (std::memcmp(sizes, detail::kTypeSizes, 4) != 0)
    throw InputError(path.string(), "header", "checkpoint written on another kind of machine (number sizes differ)");
  const std::string payload = file.substr(at);
  if (payload.size() != length)
    throw InputError(path.string(), "header", "checkpoint truncated: " + std::to_string(payload.size()) +
                                                  " bytes of payload, the header says " + std::to_string(length));
  if (CalcWordChecksum64(payload) != hash)
    throw InputError(path.string(), "payload", "checkpoint damaged: its hash does not match the header");
  RunCheckpoint checkpoint;
  detail::ArchiveReader reader(payload, path.string());
  detail::Visit(reader, checkpoint);
  if (!reader.AtEnd()) reader.Fail("has bytes after its last field");
  return checkpoint;
}

}  // namespace kneesim
