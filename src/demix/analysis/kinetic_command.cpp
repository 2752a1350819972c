// `analyze kinetic` (derived_commands.hpp): the kinetic-theory relative velocity v_s - v_l
// [4.1]-[4.14] from the measured profiles, beside the measured one.
#include <fmt/format.h>

#include <numbers>
#include <utility>

#include "demix/analysis/bins_option.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/kinetic_theory.hpp"
#include "demix/analysis/profiles.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

namespace {

/// The small and large species (indices into d.species_names) and their mean radii over the
/// counted particles of the window.
struct SpeciesPair {
  std::size_t small = 0, large = 0;
  double r_small = 0.0, r_large = 0.0;
};

/// --small/--large when given, else the two species with particles in the window, ordered by
/// their mean radius.
SpeciesPair species_pair(const Dataset& d, const DerivedOutput& o, const KineticArgs& a) {
  const std::size_t ns = d.species_names.size();
  std::vector<double> rsum(ns, 0.0);
  std::vector<long> rcount(ns, 0);
  for (const Frame& f : d.frames) {
    if (!(f.time >= o.from && f.time <= o.to)) continue;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!o.include_fixed && f.motion[i] >= 0) continue;
      rsum[static_cast<std::size_t>(f.species[i])] += f.radius[i];
      ++rcount[static_cast<std::size_t>(f.species[i])];
    }
  }
  std::vector<std::size_t> present;
  for (std::size_t s = 0; s < ns; ++s)
    if (rcount[s] > 0) present.push_back(s);
  std::string known;
  for (std::size_t s : present) known += (known.empty() ? "" : ", ") + d.species_names[s];
  const auto find = [&](const std::string& name, const char* opt) {
    for (std::size_t s : present)
      if (d.species_names[s] == name) return s;
    throw InputError(fmt::format("{} '{}': not a species with particles in the window of {}; allowed: {}", opt, name,
                                 d.source, known));
  };
  std::size_t is = 0, il = 0;
  if (!a.small.empty() || !a.large.empty()) {
    if (a.small.empty() || a.large.empty()) throw InputError("--small and --large go together");
    is = find(a.small, "--small");
    il = find(a.large, "--large");
    if (is == il) throw InputError(fmt::format("--small and --large name the same species '{}'", a.small));
  } else {
    if (present.size() != 2) {
      throw InputError(
          fmt::format("{}: {} species with particles in the window ({}); the prediction is for two: give "
                      "--small NAME --large NAME",
                      d.source, present.size(), known));
    }
    is = present[0];
    il = present[1];
    if (rsum[il] / static_cast<double>(rcount[il]) < rsum[is] / static_cast<double>(rcount[is])) std::swap(is, il);
  }
  return {is, il, rsum[is] / static_cast<double>(rcount[is]), rsum[il] / static_cast<double>(rcount[il])};
}

/// The pair of [4.1]-[4.14]: radii (given or the mean ones), masses of material density, e.
kinetic::Pair kinetic_pair(const SpeciesPair& sp, const KineticArgs& a) {
  kinetic::Pair pair;
  pair.ri = a.radii.empty() ? sp.r_small : a.radii[0];
  pair.rk = a.radii.empty() ? sp.r_large : a.radii[1];
  pair.mi = a.density * 4.0 / 3.0 * std::numbers::pi * pair.ri * pair.ri * pair.ri;
  pair.mk = a.density * 4.0 / 3.0 * std::numbers::pi * pair.rk * pair.rk * pair.rk;
  pair.e = a.restitution;
  pair.form = parse_name(kinetic::kPressureFormNames, "--pressure", a.pressure);
  return pair;
}

/// The CSV of the prediction per bin, with the measured v_s - v_l along component `comp`.
NumericTable kinetic_table(const Profiles& p, const kinetic::Prediction& pr, const SpeciesProfile& ps,
                           const SpeciesProfile& pl, int comp) {
  NumericTable t;
  t.head = {"bin_lo", "bin_hi", "bin_center", "f_s",  "f_l",  "T_s",  "T_l",  "n_s",        "n_l",
            "TD_s",   "TD_l",   "TD_mix",     "g_ss", "g_ll", "g_sl", "K_ss", "K_ll",       "K_sl",
            "P_s",    "P_l",    "D_sl",       "dP",   "dT",   "dn",   "d",    "v_rel_pred", "v_rel_meas"};
  for (std::size_t k = 0; k < p.center.size(); ++k) {
    const kinetic::State& s = pr.state[k];
    const double meas = ps.vel[k][static_cast<std::size_t>(comp)] - pl.vel[k][static_cast<std::size_t>(comp)];
    t.rows.push_back({p.lo[k], p.hi[k], p.center[k], s.fi,     s.fk,     s.Ti,     s.Tk,    s.ni,        s.nk,
                      s.TDi,   s.TDk,   s.TD,        s.gii,    s.gkk,    s.gik,    s.Kii,   s.Kkk,       s.Kik,
                      s.Pi,    s.Pk,    s.Dik,       pr.dP[k], pr.dT[k], pr.dn[k], pr.d[k], pr.v_rel[k], meas});
  }
  return t;
}

}  // namespace

void check_kinetic_args(const KineticArgs& a) {
  parse_name(kCartesianAxisNames, "--axis (the segregation direction, slabs)", a.axis);
  if (!(a.density > 0)) throw InputError(fmt::format("--density {}: must be > 0", a.density));
  if (!(a.restitution >= 0 && a.restitution <= 1))
    throw InputError(fmt::format("--restitution {}: allowed 0 <= e <= 1", a.restitution));
  parse_name(kinetic::kPressureFormNames, "--pressure", a.pressure);
  if (!a.radii.empty() && (a.radii.size() != 2 || !(a.radii[0] > 0 && a.radii[1] > 0)))
    throw InputError("--radii R_SMALL R_LARGE: two positive radii, m");
}

std::string kinetic_command(const Dataset& d, const DerivedOutput& o, const KineticArgs& a) {
  check_kinetic_args(a);
  const std::vector<double> no_center{0.0, 0.0};
  ProfileOptions po;
  po.bins = bins_from_options(d, a.axis, a.bins, a.range, no_center, true);
  if (!a.z_range.empty()) restrict_to_layer(po.bins, d, a.z_range);
  po.t_from = o.from;
  po.t_to = o.to;
  po.include_fixed = o.include_fixed;
  po.density = a.density;
  const SpeciesPair sp = species_pair(d, o, a);
  const kinetic::Pair pair = kinetic_pair(sp, a);
  const Profiles p = compute_profiles(d, po);
  const SpeciesProfile* ps = nullptr;
  const SpeciesProfile* pl = nullptr;
  for (const auto& s : p.species) {
    if (s.name == d.species_names[sp.small]) ps = &s;
    if (s.name == d.species_names[sp.large]) pl = &s;
  }
  if (!ps || !pl) throw InputError(fmt::format("{}: a species has no particles in the bins", d.source));
  const kinetic::Prediction pr = kinetic::predict(pair, p.center, ps->f, pl->f, ps->T, pl->T);
  write_file_atomically(o.out, table_csv_text(kinetic_table(p, pr, *ps, *pl, a.axis[0] - 'x')));
  return fmt::format("kinetic: {} frames, small '{}' (r = {:.4g} m), large '{}' (r = {:.4g} m), {} bins → {}", p.frames,
                     d.species_names[sp.small], pair.ri, d.species_names[sp.large], pair.rk, p.center.size(), o.out);
}

}  // namespace demix::analysis
