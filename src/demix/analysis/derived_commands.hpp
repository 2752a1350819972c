#pragma once
// `demix analyze clusters|index|erf|kinetic` as library calls (SPEC §3.3–3.4, docs/analysis.md):
// contact clusters, the segregation index σ̄(t) and its fits, the shear-band erf fit [2.1] with
// the prediction [2.2], and the kinetic-theory segregation velocity [4.1]–[4.14] beside the
// measured one. The command reads the particles (a Dataset); each call checks what was given
// (InputError: the command's exit code 2), writes its files and returns its summary line.
#include <limits>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

/// What every derived subcommand writes and which particles it counts.
struct DerivedOutput {
  std::string out;  ///< the CSV to write
  bool include_fixed = false;
  double from = -std::numeric_limits<double>::infinity(), to = std::numeric_limits<double>::infinity();
};

struct ClustersArgs {
  std::string sizes;  ///< also the cluster-size distribution CSV (empty: no)
};

struct IndexArgs {
  std::string axis = "y", species, fit, json;
  int bins = 0;
  std::vector<double> range, center{0.0, 0.0};
  double t0 = 0.0;
};

struct ErfArgs {
  std::vector<double> center{0.0, 0.0}, r_range, z_range;
  int r_bins = 0, z_bins = 0;
  double omega = std::numeric_limits<double>::quiet_NaN(), fill_height = std::numeric_limits<double>::quiet_NaN(),
         split = std::numeric_limits<double>::quiet_NaN(), base = 0.0;
  std::string grid, json;
};

struct KineticArgs {
  std::string axis = "y", small, large, pressure = "mixture";
  int bins = 0;
  std::vector<double> range, radii;
  std::vector<double> z_range;  ///< LO HI: the bins restricted to this height layer (empty: all heights)
  double density = 2520.0, restitution = 0.9;
};

/// `analyze regions`: named stretches of one axis, followed over time windows.
struct RegionsArgs {
  std::string axis = "y";
  std::vector<double> center{0.0, 0.0};  ///< CX CY of the r axis
  std::vector<double> z_range;           ///< LO HI: the regions restricted to this height layer
  /// NAME=LO,HI: a region LO < s < HI of the axis (m); at least one.
  std::vector<std::string> regions;
  /// A-B: also the differences region A − region B of the concentrations and fluxes.
  std::vector<std::string> differences;
  double window = 0.0;  ///< s; 0: one window over the whole time span
};

/// The checks of the options that need no particles (made before the input is read).
void check_regions_args(const RegionsArgs& a);
void check_index_args(const IndexArgs& a);
void check_erf_args(const ErfArgs& a);
void check_kinetic_args(const KineticArgs& a);

/// Contact clusters per frame: N_c/N distribution, N_cm/N (SPEC §3.3).
std::string clusters_command(const Dataset& d, const DerivedOutput& o, const ClustersArgs& a);
/// Segregation index σ(t) and its one- or two-stage fit (SPEC §3.3).
std::string index_command(const Dataset& d, const DerivedOutput& o, const IndexArgs& a);
/// Shear band: ω(r, z), the erf fit [2.1] per height, the prediction [2.2].
std::string erf_command(const Dataset& d, const DerivedOutput& o, const ErfArgs& a);
/// Kinetic-theory v_s - v_l [4.1]-[4.14] beside the measured one.
std::string kinetic_command(const Dataset& d, const DerivedOutput& o, const KineticArgs& a);
/// Time series of the solids fraction, concentration and relative flux [3.16], [3.22] of every
/// species in named regions, and the differences between regions (SPEC §3.3, Figs 4.8, 4.17, 5.7).
std::string regions_command(const Dataset& d, const DerivedOutput& o, const RegionsArgs& a);

}  // namespace demix::analysis
