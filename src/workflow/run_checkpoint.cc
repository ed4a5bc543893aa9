#include "kneesim/workflow/run_checkpoint.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/common/field_list.h"
#include "kneesim/common/hash.h"
#include "kneesim/output/run_summary.h"

namespace kneesim {
namespace detail {

// One list of fields serves writing and reading: Visit(archive, object) names every
// field once, and the archive either appends its bytes or fills it from the file.
// The knee state and the contact states list their fields themselves (VisitFields,
// checked at their definition to name every field); the result structs are listed
// here, and checked here to have as many fields as listed (a new field fails the
// build until it is added to its Visit).
static_assert(CountAggregateFields<KneeConfiguration>() == 6, "KneeConfiguration changed: update Visit()");
static_assert(CountAggregateFields<KneeVelocity>() == 5, "KneeVelocity changed: update Visit()");
static_assert(CountAggregateFields<ProximityCounters>() == 3, "ProximityCounters changed: update Visit()");
static_assert(CountAggregateFields<ContactRegionSummary>() == 9, "ContactRegionSummary changed: update Visit()");
static_assert(CountAggregateFields<KneeForces>() == 14, "KneeForces changed: update Visit()");
static_assert(CountAggregateFields<LoadSplit>() == 7, "LoadSplit changed: update Visit()");
static_assert(CountAggregateFields<SampleKinematics>() == 12, "SampleKinematics changed: update Visit()");
static_assert(CountAggregateFields<SolverDiagnostics>() == 8, "SolverDiagnostics changed: update Visit()");
static_assert(CountAggregateFields<SampleResult>() == 11, "SampleResult changed: update Visit()");
static_assert(CountAggregateFields<RunCheckpoint>() == 3, "RunCheckpoint changed: update Visit()");

class ArchiveWriter {
 public:
  static constexpr bool kReading = false;
  template <class T>
  void Raw(T* values, std::size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    // An empty vector's data() may be null, which memcpy (called by append) must
    // never be given, even for zero bytes.
    if (count == 0) return;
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
    if (n == 0) return;  // values may be null (an empty vector's data())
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

// Every overload is declared first, so that each can name any other.
template <class A> void Visit(A& a, KneeConfiguration& q);
template <class A> void Visit(A& a, ProximityCounters& c);
template <class A> void Visit(A& a, MeshContactHistory& h);
template <class A> void Visit(A& a, MeshContactCaches& c);
template <class A> void Visit(A& a, MeshContactResults& r);
template <class A> void Visit(A& a, MeshContactState& s);
template <class A> void Visit(A& a, KneeVelocity& v);
template <class A> void Visit(A& a, KneeState& s);

// An object that lists its own fields (T::VisitFields).
template <class A, class T>
void VisitListed(A& a, T& object) {
  T::VisitFields([&](auto field) { Visit(a, object.*field); });
}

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
void Visit(A& a, MeshContactHistory& h) { VisitListed(a, h); }
template <class A>
void Visit(A& a, MeshContactCaches& c) { VisitListed(a, c); }
template <class A>
void Visit(A& a, MeshContactResults& r) { VisitListed(a, r); }
template <class A>
void Visit(A& a, MeshContactState& s) { VisitListed(a, s); }
template <class A>
void Visit(A& a, KneeVelocity& v) {
  Visit(a, v.psi_rate), Visit(a, v.phi_rate), Visit(a, v.v_GI), Visit(a, v.v_GP), Visit(a, v.w_GP);
}
template <class A>
void Visit(A& a, KneeState& s) { VisitListed(a, s); }
template <class A>
void Visit(A& a, ContactRegionSummary& r) {
  Visit(a, r.f_on_B_W), Visit(a, r.normal_force), Visit(a, r.area), Visit(a, r.peak_pressure);
  Visit(a, r.p_WCoP), Visit(a, r.max_penetration), Visit(a, r.active_nodes), Visit(a, r.yielded_area);
  Visit(a, r.max_permanent_set);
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
// 6: the contact clusters' culled poses; 7: friction anchors kept only in contact;
// 10: the contact state as history, caches and results, with permanent sets
constexpr std::uint32_t kFormatVersion = 10;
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
