#pragma once
// PerformanceTable: a rotor's steady aerodynamic coefficients on a (pitch, tip-speed-ratio) grid,
// and the two file formats it comes in.
//
//   Cp(theta, lambda) = P_aero / (0.5 rho pi R^2 v^3)
//   Ct(theta, lambda) = F_thrust / (0.5 rho pi R^2 v^2)
//   Cq(theta, lambda) = Q_aero / (0.5 rho pi R^3 v^2)   (Cq = Cp / lambda, up to rounding)
//   lambda = omega_r R / v
//
// Files:
// - ROSCO text (`Cp_Ct_Cq.*.txt`, what the ROSCO toolbox writes for any turbine): read only.
//   Pitch is in degrees there; it is converted to radians here, at the edge, with
//   pitch_deg_to_rad.
// - The project's CSV (`configs/turbines/NAME_performance.csv`), read and written, v1:
//
//     # farm-cosim rotor performance table v1
//     # source: <provenance, one line>
//     # reference_wind_m_s: 11.4
//     # pitch: 104 values, deg; tsr: 48 values
//     pitch_deg,tsr,cp,ct,cq
//     -1,3,0.090725,0.19366700000000001,0.030270999999999999
//     ...
//
//   One row per grid node in TSR-major order: all pitch values (ascending) for the first TSR, then
//   all pitch values for the second TSR, and so on, i.e. the reading order of a ROSCO block.
//   Numbers are written with %.17g, so every double reads back bit for bit. Blank lines are
//   ignored; further `#` lines are comments.
//
// Every malformed input is one ConfigError naming the file, `line N` (1-based) and what was
// expected, so a user can fix a hand-edited table without reading this code.
#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace farm::core {

struct PerformanceTable {
  std::vector<double> pitch_rad;  // strictly ascending (files hold degrees; see pitch_deg_to_rad)
  std::vector<double> tsr;        // strictly ascending, > 0
  double reference_wind_m_s = 0;  // wind speed the table was computed at (informative; 0: unknown)
  Eigen::MatrixXd cp, ct, cq;     // rows = tsr index, cols = pitch index
  std::string source;             // provenance text, e.g. the original file path
};

// The one degree-to-radian conversion used by both readers: rad = deg * (pi / 180).
double pitch_deg_to_rad(double pitch_deg);
// The degree value that the CSV writer stores for a pitch in radians. When pitch_rad came from
// pitch_deg_to_rad (every table read from a file), the result d satisfies
// pitch_deg_to_rad(d) == pitch_rad exactly, which is what makes the CSV round trip bit-exact. A
// pitch set directly in radians may have no such preimage (rad values are denser than deg*pi/180
// in places); it then gets the nearest one, and reads back within one ulp.
double pitch_rad_to_deg(double pitch_rad);

// Throws std::invalid_argument naming the first problem if `t` is not a complete grid: at least
// 2 values per axis, strictly ascending axes, TSR > 0, matrices of size tsr x pitch, every value
// finite. The readers guarantee this; it guards tables built in code.
void check_performance_table(const PerformanceTable& t);

// Reads a ROSCO `Cp_Ct_Cq` text file. Sections are found by their comment headers (`# Pitch angle
// vector`, `# TSR vector`, `# Wind speed vector`, `# Power coefficient`, `# Thrust coefficient`,
// `# Torque coefficient`, any case and spacing), not by line numbers. `source` is set to the path.
PerformanceTable read_rosco_performance(const std::filesystem::path& file);

// Reads the project's CSV (format above).
PerformanceTable read_performance_csv(const std::filesystem::path& file);

// Writes the project's CSV. Line breaks in `t.source` become spaces (the source is one header
// line). Throws std::invalid_argument for an invalid table, std::runtime_error if the file cannot
// be written.
void write_performance_csv(const PerformanceTable& t, const std::filesystem::path& file);

// Converts a ROSCO file to the project's CSV, writing the source path into the header:
// `# source: <source_note>; converted from <rosco_file>` (just the second part if the note is
// empty).
void import_rosco_performance(const std::filesystem::path& rosco_file,
                              const std::filesystem::path& out_csv, const std::string& source_note);

}  // namespace farm::core
