#pragma once
// The profiles `demix analyze INPUT …` computes, as a request: the options of the command
// (docs/analysis.md, "Profiles") turned into analysis::ProfileOptions with the command's checks
// and messages, and the table it writes. The command line and the Python module (python/) both
// go through here, so that `run.profiles(...)` returns exactly the columns of the CSV.
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "demix/analysis/dataset.hpp"
#include "demix/analysis/profiles.hpp"

namespace demix::app {

/// The binning and averaging options of `demix analyze` (the input options are AnalysisInput's).
struct ProfileRequest {
  std::string axis, grid, flow, stress = "branch";
  int bins = 0, bins2 = 0;
  std::vector<double> range, center{0.0, 0.0}, z_range, range2, gravity;
  /// R_i R_o of a sector run's annulus, for --axis z (load_analysis_input fills it from config.toml).
  std::vector<double> annulus;
  double kernel_width = 0.0, density = 2520.0;
  double window = 0.0;  ///< > 0: a space–time map of consecutive windows of this length, s
  bool check_balance = false, include_fixed = false;
  double from = -std::numeric_limits<double>::infinity(), to = std::numeric_limits<double>::infinity();
};

/// What a request computed: the table (the CSV's columns and rows) and counts for the summary line.
struct ProfileResult {
  analysis::Table table;
  int frames = 0, contact_frames = 0, species = 0, bins = 0, windows = 0;
  double window = 0.0;  ///< the map's window length, s
  /// The command's summary line (without the output file), e.g. "12 frames (12 with contacts), 2 species, 40 bins".
  [[nodiscard]] std::string summary() const;
};

/// The checks that need no data (bins, ranges, axes, density), as the command makes them before
/// reading its input.
void check_profile_request(const ProfileRequest& r);

/// Checks the request against the data (InputError with the command's messages) and returns its
/// ProfileOptions; messages name the input by d.source.
analysis::ProfileOptions profile_options(const analysis::Dataset& d, const ProfileRequest& r);

/// The profiles of `d` (or their space–time map when r.window > 0; skipped windows are noted on
/// `notes`).
ProfileResult compute_profile_request(const analysis::Dataset& d, const ProfileRequest& r, std::ostream& notes);

}  // namespace demix::app
