#include "kneesim/output/opensim_export.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <utility>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/math/cardan_angles.h"
#include "kneesim/math/patellofemoral_kinematics.h"
#include "kneesim/math/rotation_conventions.h"

namespace kneesim {
namespace {

constexpr double kDeg = 1.0 / units::kDegree;

// OpenSim-JAM's knee_r and pf_r: body-fixed rotations about z, then x, then y.
AxisSequence OpenSimKneeSequence() { return AxisSequence{{Axis::kZ, Axis::kX, Axis::kY}}; }

// (-a1, a2, a3) of the ZXY angles of R_parent_child (kneesim axes) read in O: the
// first rotation of both joints is Rz(-flex).
Vector3 CalcJointAngles(const RotationMatrix& R_parent_child_G) {
  const RotationMatrix R_OG = MakeOpenSimFromKneesimAxes();
  const Vector3 a = CalcIntrinsicCardanAngles(R_OG * R_parent_child_G * R_OG.transpose(), OpenSimKneeSequence());
  return Vector3(-a(0), a(1), a(2));
}

// Column indices of a 3x3 matrix (row-major PREFIX_11..33) or a vector
// (PREFIX_x/y/z_SUFFIX) of a results table.
std::array<std::size_t, 9> FindMatrixColumns(const ResultsTable& table, const std::string& prefix) {
  std::array<std::size_t, 9> columns{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      columns[3 * i + j] = table.FindColumn(prefix + "_" + std::to_string(i + 1) + std::to_string(j + 1));
  return columns;
}

std::array<std::size_t, 3> FindVectorColumns(const ResultsTable& table, const std::string& prefix,
                                             const std::string& suffix) {
  const char* axes[3] = {"x", "y", "z"};
  std::array<std::size_t, 3> columns{};
  for (int i = 0; i < 3; ++i) columns[i] = table.FindColumn(prefix + "_" + axes[i] + "_" + suffix);
  return columns;
}

// Reads the cells of one row, rejecting non-finite values with the line and column.
class RowCells {
 public:
  RowCells(const ResultsTable& table, std::size_t row) : table_(table), row_(row) {}

  double Get(std::size_t column) const {
    const double value = table_.rows[row_].at(column);
    if (!std::isfinite(value)) {
      throw InputError(table_.source, table_.DescribeRow(row_) + ", column '" + table_.columns[column] + "'",
                       "value " + std::to_string(value) + " is not finite; cannot export it");
    }
    return value;
  }
  Vector3 GetVector(const std::array<std::size_t, 3>& columns) const {
    return Vector3(Get(columns[0]), Get(columns[1]), Get(columns[2]));
  }
  RotationMatrix GetRotation(const std::array<std::size_t, 9>& columns, const std::string& name) const {
    Matrix3 M;
    for (int k = 0; k < 9; ++k) M(k / 3, k % 3) = Get(columns[k]);
    return ValidateRotationMatrix(M, table_.source, table_.DescribeRow(row_) + ", columns " + name + "_11..33");
  }

 private:
  const ResultsTable& table_;
  std::size_t row_;
};

// Checks that the table has rows and that time increases strictly (OpenSim
// interpolates in time and rejects repeated times); returns the time column.
std::size_t CheckTimeColumn(const ResultsTable& table) {
  const std::size_t time = table.FindColumn("time_s");
  if (table.rows.empty()) throw InputError(table.source, "", "no data rows: nothing to export");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double t = RowCells(table, r).Get(time);
    if (r > 0 && !(t > table.rows[r - 1][time])) {
      throw InputError(table.source, table.DescribeRow(r) + ", column 'time_s'",
                       "time " + std::to_string(t) + " s does not increase (previous row " +
                           std::to_string(table.rows[r - 1][time]) + " s); OpenSim needs increasing times");
    }
  }
  return time;
}

std::vector<std::string> CommonComments(const ResultsTable& table) {
  std::vector<std::string> comments = {
      "Written by kneesim export (docs/opensim-export.md). Right knee.",
      "Axes (OpenSim): x anterior, y superior, z lateral; kneesim G: x lateral, y anterior, z proximal.",
      "Units are S.I. units (second, meters, Newtons, ...)"};
  if (table.source.find('=') == std::string::npos) comments.push_back("Source: " + table.source);
  return comments;
}

}  // namespace

RotationMatrix MakeOpenSimFromKneesimAxes() {
  RotationMatrix R_OG;
  R_OG << 0, 1, 0,  // x_O (anterior) = y_G
      0, 0, 1,      // y_O (superior) = z_G
      1, 0, 0;      // z_O (lateral)  = x_G
  return R_OG;
}

OpenSimKneeCoordinates CalcOpenSimKneeCoordinates(const RotationMatrix& R_GF, const Vector3& p_GI,
                                                  const RotationMatrix& R_FP_relative,
                                                  const Vector3& p_FP) {
  const RotationMatrix R_OG = MakeOpenSimFromKneesimAxes();
  OpenSimKneeCoordinates c;
  // Tibio-femoral: the tibia T in the femur F. The femur turns about the fixed
  // centre C, the tibia translates by p_GI, so the tibia point that sat at C at rest
  // is p_GI from C: in F axes R_GF^T p_GI.
  const RotationMatrix R_FT = R_GF.transpose();
  const Vector3 knee = CalcJointAngles(R_FT);
  c.knee_flex = knee(0);
  c.knee_add = knee(1);
  c.knee_rot = knee(2);
  c.knee_t = R_OG * (R_FT * p_GI);
  // Patello-femoral: the re-oriented patella frame in F, the patella centre from C.
  const Vector3 pf = CalcJointAngles(R_FP_relative);
  c.pf_flex = pf(0);
  c.pf_rot = pf(1);
  c.pf_tilt = pf(2);
  c.pf_t = R_OG * p_FP;
  return c;
}

void WriteOpenSimStorage(const OpenSimStorage& storage, std::ostream& out) {
  KNEESIM_DEMAND(!storage.columns.empty() && storage.columns[0] == "time");
  out << storage.name << "\n"
      << "version=1\n"
      << "nRows=" << storage.rows.size() << "\n"
      << "nColumns=" << storage.columns.size() << "\n"
      << "inDegrees=" << (storage.in_degrees ? "yes" : "no") << "\n";
  for (const std::string& line : storage.comments) {
    KNEESIM_DEMAND(line.find('=') == std::string::npos && line.find('\n') == std::string::npos);
    out << line << "\n";
  }
  out << "endheader\n";
  for (std::size_t i = 0; i < storage.columns.size(); ++i) out << (i ? "\t" : "") << storage.columns[i];
  out << "\n";
  char text[40];
  for (const std::vector<double>& row : storage.rows) {
    KNEESIM_DEMAND(row.size() == storage.columns.size());
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(text, sizeof text, "%.10g", row[i] == 0.0 ? 0.0 : row[i]);
      out << (i ? "\t" : "") << text;
    }
    out << "\n";
  }
}

OpenSimStorage MakeOpenSimKinematics(const ResultsTable& table) {
  const std::size_t time = CheckTimeColumn(table);
  const auto R_GF_columns = FindMatrixColumns(table, "R_GF");
  const auto R_FP_columns = FindMatrixColumns(table, "R_FP");
  const auto p_GI_columns = FindVectorColumns(table, "p_GI", "mm");
  const auto p_FP_columns = FindVectorColumns(table, "p_FP", "mm");
  const std::array<std::size_t, 3> angle_columns = {table.FindColumn("patella_flexion_deg"),
                                                    table.FindColumn("patella_spin_deg"),
                                                    table.FindColumn("patella_tilt_deg")};

  OpenSimStorage storage;
  storage.name = "kneesim_kinematics";
  storage.in_degrees = true;
  storage.comments = CommonComments(table);
  storage.comments.insert(
      storage.comments.end(),
      {"Coordinates of the OpenSim-JAM lenhart2015 joints knee_r (tibia in femur) and pf_r (patella in femur).",
       "Angles in degrees, translations in meters.",
       "knee_flex_r knee_add_r knee_rot_r: Grood-Suntay femoral angles of kneesim (R_GF Rz(psi) Ry(phi) Rx(theta)):",
       "  knee_flex_r is flexion_deg, knee_add_r is -varus_valgus_deg (+ varus), knee_rot_r is tibial_rotation_deg "
       "(+ internal).",
       "knee_tx_r knee_ty_r knee_tz_r: tibia translation relative to the femur in femoral axes; both joint frames at",
       "  the femoral centre C at rest (zero in the reference pose); from p_GI and R_GF.",
       "pf_flex_r pf_rot_r pf_tilt_r: kneesim flexion-spin-tilt (cardan XYZ of R_FP, relative to the first solved",
       "  sample of the run, the reference of the patella_*_deg columns):",
       "  pf_flex_r is -patella_flexion_deg, pf_rot_r is patella_spin_deg, pf_tilt_r is patella_tilt_deg.",
       "pf_tx_r pf_ty_r pf_tz_r: patella centre from C in femoral axes (p_FP)."});
  storage.columns = {"time",    "knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r", "knee_tz_r",
                     "pf_flex_r", "pf_rot_r",  "pf_tilt_r",  "pf_tx_r",    "pf_ty_r",   "pf_tz_r"};

  // kneesim's patellar angles are relative to the first solved sample, which need
  // not be the first row (a flexed first sample is approached from full extension):
  // the first row's angles give that reference, R_FP0 = R_rel^T R_FP.
  RotationMatrix R_FP0 = RotationMatrix::Identity();
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const RowCells cells(table, r);
    const RotationMatrix R_GF = cells.GetRotation(R_GF_columns, "R_GF");
    const RotationMatrix R_FP = cells.GetRotation(R_FP_columns, "R_FP");
    if (r == 0) {
      const PatellofemoralAngles first{cells.Get(angle_columns[0]) * units::kDegree,
                                       cells.Get(angle_columns[1]) * units::kDegree,
                                       cells.Get(angle_columns[2]) * units::kDegree};
      R_FP0 = MakePatellofemoralRotation(first).transpose() * R_FP;
    }
    const Vector3 p_GI = cells.GetVector(p_GI_columns) * units::kMillimetre;
    const Vector3 p_FP = cells.GetVector(p_FP_columns) * units::kMillimetre;
    OpenSimKneeCoordinates c;
    try {
      c = CalcOpenSimKneeCoordinates(R_GF, p_GI, R_FP * R_FP0.transpose(), p_FP);
    } catch (const NumericalError& e) {
      throw NumericalError(table.source + ": " + table.DescribeRow(r) + ": " + e.what());
    }
    storage.rows.push_back({cells.Get(time), c.knee_flex * kDeg, c.knee_add * kDeg, c.knee_rot * kDeg,
                            c.knee_t.x(), c.knee_t.y(), c.knee_t.z(), c.pf_flex * kDeg, c.pf_rot * kDeg,
                            c.pf_tilt * kDeg, c.pf_t.x(), c.pf_t.y(), c.pf_t.z()});
  }
  return storage;
}

OpenSimStorage MakeOpenSimForces(const ResultsTable& table) {
  const std::size_t time = CheckTimeColumn(table);
  const auto contact_columns = FindVectorColumns(table, "contact", "N");
  const auto moment_columns = FindVectorColumns(table, "M", "Nm");
  // Scalars copied as they are, in N.
  const std::pair<const char*, const char*> scalars[] = {
      {"tf_contact_force_medial", "medial_force_N"}, {"tf_contact_force_lateral", "lateral_force_N"},
      {"pf_contact_force", "pf_force_N"},            {"pt_force", "pt_force_N"},
      {"quad_force", "quad_force_N"},                {"mcl_force", "mcl_force_N"},
      {"lcl_force", "lcl_force_N"}};
  std::vector<std::size_t> scalar_columns;
  for (const auto& s : scalars) scalar_columns.push_back(table.FindColumn(s.second));

  OpenSimStorage storage;
  storage.name = "kneesim_forces";
  storage.in_degrees = false;
  storage.comments = CommonComments(table);
  storage.comments.insert(
      storage.comments.end(),
      {"Forces in newtons, moments in newton meters.",
       "tf_contact_force_x/y/z: tibio-femoral contact force on the femur (contact_*_N), compression +y.",
       "tf_contact_moment_x/y/z: its moment about the insert origin O (M_*_Nm).",
       "  Both are components along the tibial axes mapped to OpenSim: x from kneesim y, y from z, z from x.",
       "tf_contact_force_medial/lateral, pf_contact_force: contact force magnitudes (medial_force_N, lateral_force_N,",
       "  pf_force_N). pt_force, quad_force, mcl_force, lcl_force: tendon and ligament tensions (the *_force_N "
       "columns)."});
  storage.columns = {"time", "tf_contact_force_x", "tf_contact_force_y", "tf_contact_force_z",
                     "tf_contact_moment_x", "tf_contact_moment_y", "tf_contact_moment_z"};
  for (const auto& s : scalars) storage.columns.push_back(s.first);

  const RotationMatrix R_OG = MakeOpenSimFromKneesimAxes();
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const RowCells cells(table, r);
    const Vector3 f_O = R_OG * cells.GetVector(contact_columns);
    const Vector3 m_O = R_OG * cells.GetVector(moment_columns);
    std::vector<double> row = {cells.Get(time), f_O.x(), f_O.y(), f_O.z(), m_O.x(), m_O.y(), m_O.z()};
    for (std::size_t column : scalar_columns) row.push_back(cells.Get(column));
    storage.rows.push_back(std::move(row));
  }
  return storage;
}

OpenSimExportFiles WriteOpenSimExport(const ResultsTable& table, const std::filesystem::path& dir) {
  // Build both tables first, so bad input leaves no half-written folder.
  const OpenSimStorage kinematics = MakeOpenSimKinematics(table);
  const OpenSimStorage forces = MakeOpenSimForces(table);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string(), "", "cannot create the folder: " + error.message());
  const OpenSimExportFiles files{dir / "kinematics.mot", dir / "forces.sto"};
  const std::pair<const std::filesystem::path*, const OpenSimStorage*> outputs[] = {
      {&files.kinematics, &kinematics}, {&files.forces, &forces}};
  for (const auto& [path, storage] : outputs) {
    std::ofstream out(*path);
    if (!out) throw InputError(path->string(), "", "cannot open for writing");
    WriteOpenSimStorage(*storage, out);
    out.flush();
    if (!out) throw InputError(path->string(), "", "write failed");
  }
  return files;
}

}  // namespace kneesim
