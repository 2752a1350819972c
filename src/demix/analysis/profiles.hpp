#pragma once
// Bin profiles of the fields [3.16]–[3.22] per species and mixture, the coordination number Z,
// contact stress [6.23]–[6.25] with its species split, kinetic stress and the partition
// coefficients ψ and R (SPEC §3.1–3.2), averaged over the frames of a time window. Components are
// in the bins' frame (Bins::basis_at): Cartesian for slabs, polar (u = θ, v = r, w = z; tensor
// indices x, y, z = θ, r, z) for shells and r–z cells.
#include <array>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "demix/analysis/bins.hpp"
#include "demix/analysis/dataset.hpp"
#include "demix/core/csv.hpp"

namespace demix::analysis {

enum class StressMethod {
  branch,  ///< each contact spread along its branch vector (fraction of the segment in each bin)
  point,   ///< each contact wholly in the bin holding its contact point (the dissertation's)
  kernel,  ///< the branch segment smeared by a Gaussian of standard deviation kernel_width along
           ///< the binned coordinate (Weinhart et al. coarse-graining); slab bins only
};

/// The names of the stress methods on the command line (--stress).
inline constexpr std::array<NamedValue<StressMethod>, 3> kStressMethodNames{
    {{"branch", StressMethod::branch}, {"point", StressMethod::point}, {"kernel", StressMethod::kernel}}};
/// The names of the flow directions (--flow): ProfileOptions::flow_axis 0, 1, 2 and 3 (θ, azimuthal,
/// with --axis r).
inline constexpr std::array<NamedValue<int>, 4> kFlowAxisNames{{{"x", 0}, {"y", 1}, {"z", 2}, {"theta", 3}}};

struct ProfileOptions {
  Bins bins;
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();
  bool include_fixed = false;  ///< also average prescribed (rough wall, frozen) particles
  StressMethod method = StressMethod::branch;
  double density = 2520.0;      ///< ρ_m of the particle material, kg/m³ (kinetic stress)
  bool t_to_exclusive = false;  ///< frames with time < t_to only (consecutive time windows)
  /// List every species that has counted particles in any frame of the data set, not only those
  /// in the window (so that the windows of a space–time map share their columns).
  bool all_species = false;
  double kernel_width = 0.0;  ///< StressMethod::kernel: the Gaussian's standard deviation W, m
  /// ≥ 0: the streamwise axis (0 x, 1 y, 2 z; 3 θ about the shells' axis); adds the rheology
  /// columns shear_rate, pressure, tau, mu, I, d_mean [1.1, 1.3]. 0–2: 1-D slab bins; 3: shells,
  /// optionally z-restricted. Needs contacts. (Shells and r–z cells always get u_r, u_theta.)
  int flow_axis = -1;
  /// Adds the momentum-balance columns dsigma_<a>x_d<a>, dsigma_<a>y_d<a>, dsigma_<a>z_d<a> of
  /// the total stress σ^c + σ^k along the binned axis a (1-D slab bins, needs contacts).
  bool balance = false;
  /// Gravity g, m/s², for the body-force term ρ_m f g of the balance (`--gravity`; default none).
  Vec3 gravity{0.0, 0.0, 0.0};
};

/// Symmetric tensor components in the order xx yy zz xy xz yz.
using Sym6 = std::array<double, 6>;
inline constexpr const char* kSymNames[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
/// Velocity-fluctuation correlations in the order uu vv ww uv uw vw [3.18].
inline constexpr const char* kCorrNames[6] = {"uu", "vv", "ww", "uv", "uw", "vw"};

/// Profiles of one species (or of the mixture), one value per bin; NaN where undefined.
struct SpeciesProfile {
  std::string name;
  std::vector<double> f, phi, T;               ///< [3.16], φ = f/f_mix, [3.19]
  std::vector<std::array<double, 3>> vel;      ///< ū v̄ w̄ [3.17]
  std::vector<Sym6> corr;                      ///< [3.18]
  std::vector<std::array<double, 3>> flux;     ///< f_i (ū_i − ū_mix) etc. [3.22] (species only)
  std::vector<Sym6> sigma_c, sigma_k;          ///< Pa, compressive positive [6.23]–[6.25]
  std::vector<double> psi_c, psi_k, R_c, R_k;  ///< yy partition coefficients (species only)
};

/// The contact stress of the contacts between one pair of kinds of particle (Fig 6.6a).
struct PairStress {
  std::string name;           ///< "<a>_<b>": two species names, or a species name and "wall"
  std::vector<Sym6> sigma_c;  ///< per bin, Pa, compressive positive, in the bins' frame
};

/// The name of the partner kind that is not a counted species: a wall, or a particle that the
/// profiles do not count (prescribed rough or glued particles unless include_fixed).
inline constexpr const char* kWallPartner = "wall";

struct Profiles {
  std::vector<double> lo, hi, center;  ///< per bin (2-D cells: of the first axis)
  /// 2-D cells (Bins::n2 > 0, not restrict_only): the second axis's edges and centre per cell,
  /// and the axes' names (x, y, z, r) for the columns <a>_lo, <a>_hi, <a>_center.
  bool grid = false;
  std::vector<double> lo2, hi2, center2;
  std::string axis1_name, axis2_name;
  std::vector<SpeciesProfile> species;  ///< the species that have counted particles
  SpeciesProfile mix;
  std::vector<double> Z;  ///< contacts per particle
  /// The contact stress [6.23] split by the pair of kinds that each contact joins: every
  /// unordered pair of the listed species (a before b in species order, like pairs included),
  /// then each species with kWallPartner, then kWallPartner with itself (a contact that neither
  /// end's species counts). Each contact is in exactly one pair, so the pairs add up to
  /// mix.sigma_c (up to rounding). Empty without contacts.
  std::vector<PairStress> pair_sigma_c;
  /// The same pairs under the names of Fig 6.6a for a mixture of exactly two listed species:
  /// "ss", "sl", "ll" with s the species of smaller mean particle radius (counted particles of
  /// every frame of the data) and l the larger. Empty without contacts, with another number of
  /// species, with equal mean radii, or when a species is itself named ss, sl or ll.
  std::vector<PairStress> size_pair_sigma_c;
  std::vector<double> d_mean;  ///< volume-weighted mean diameter of the counted particles, m
  int frames = 0, contact_frames = 0;
  bool have_contacts = false;
  /// Further named columns (one value per bin), written after the standard ones.
  std::vector<std::pair<std::string, std::vector<double>>> extra;
};

/// A table of named columns: the CSV of one window, or of a space–time map.
using Table = NumericTable;

/// Fraction of the segment from s0 to s0 + ds smeared by a Gaussian of standard deviation W that
/// lies below e: ∫₀¹ Φ((e − s0 − t ds)/W) dt (Φ the standard normal distribution function).
double kernel_below(double e, double s0, double ds, double W);

/// Averages over the frames with t_from ≤ time ≤ t_to. Throws InputError if there are none.
Profiles compute_profiles(const Dataset& d, const ProfileOptions& o);

/// One row per bin with the named columns of docs/analysis.md.
Table profile_table(const Profiles& p);

/// Writes a table as CSV via a temporary file renamed into place; NaN is written `nan`.
void write_csv(const Table& t, const std::string& path);

/// Writes one row per bin with named columns (docs/analysis.md): write_csv(profile_table(p)).
void write_profiles_csv(const Profiles& p, const std::string& path);

/// A time window of a space–time map: frames with from ≤ t < to (≤ to for the last window).
struct TimeWindow {
  double from = 0.0, to = 0.0, centre = 0.0;
  bool last = false;
};

/// Splits [t_from, t_to] (infinite ends: the first or last frame time of the data) into
/// consecutive windows of length dt, the last one reaching or passing the end. The edges are
/// moved down by 1e-9 dt so that a frame at an edge (up to rounding) opens the later window.
std::vector<TimeWindow> time_windows(const Dataset& d, double t_from, double t_to, double dt);

/// Space–time map: profiles of each window of `time_windows(d, o.t_from, o.t_to, dt)`, one row
/// per (window, bin) with a leading column `t` (window centre, s) and then the columns of
/// profile_table. A window without frames is skipped with a line on `notes`. Throws InputError
/// if no window has frames, or if the windows' columns differ (contacts in some frames only).
Table window_map(const Dataset& d, const ProfileOptions& o, double dt, std::ostream& notes);

}  // namespace demix::analysis
