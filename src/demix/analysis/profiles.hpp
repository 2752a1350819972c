#pragma once
// Bin profiles of the fields [3.16]–[3.22] per species and mixture, the coordination number Z,
// contact stress [6.23]–[6.25] with its species split, kinetic stress and the partition
// coefficients ψ and R (SPEC §3.1–3.2), averaged over the frames of a time window.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "demix/analysis/bins.hpp"
#include "demix/analysis/dataset.hpp"

namespace demix::analysis {

enum class StressMethod {
  branch,  ///< each contact spread along its branch vector (fraction of the segment in each bin)
  point,   ///< each contact wholly in the bin holding its contact point (the dissertation's)
};

struct ProfileOptions {
  Bins bins;
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();
  bool include_fixed = false;  ///< also average prescribed (rough wall, frozen) particles
  StressMethod method = StressMethod::branch;
  double density = 2520.0;     ///< ρ_m of the particle material, kg/m³ (kinetic stress)
};

/// Symmetric tensor components in the order xx yy zz xy xz yz.
using Sym6 = std::array<double, 6>;
inline constexpr const char* kSymNames[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
/// Velocity-fluctuation correlations in the order uu vv ww uv uw vw [3.18].
inline constexpr const char* kCorrNames[6] = {"uu", "vv", "ww", "uv", "uw", "vw"};

/// Profiles of one species (or of the mixture), one value per bin; NaN where undefined.
struct SpeciesProfile {
  std::string name;
  std::vector<double> f, phi, T;                 ///< [3.16], φ = f/f_mix, [3.19]
  std::vector<std::array<double, 3>> vel;        ///< ū v̄ w̄ [3.17]
  std::vector<Sym6> corr;                        ///< [3.18]
  std::vector<std::array<double, 3>> flux;       ///< f_i (ū_i − ū_mix) etc. [3.22] (species only)
  std::vector<Sym6> sigma_c, sigma_k;            ///< Pa, compressive positive [6.23]–[6.25]
  std::vector<double> psi_c, psi_k, R_c, R_k;    ///< yy partition coefficients (species only)
};

struct Profiles {
  std::vector<double> lo, hi, center;
  std::vector<SpeciesProfile> species;  ///< the species that have counted particles
  SpeciesProfile mix;
  std::vector<double> Z;                ///< contacts per particle
  int frames = 0, contact_frames = 0;
  bool have_contacts = false;
};

/// Averages over the frames with t_from ≤ time ≤ t_to. Throws InputError if there are none.
Profiles compute_profiles(const Dataset& d, const ProfileOptions& o);

/// Writes one row per bin with named columns (docs/analysis.md), via a temporary file renamed
/// into place. NaN is written `nan`.
void write_profiles_csv(const Profiles& p, const std::string& path);

}  // namespace demix::analysis
