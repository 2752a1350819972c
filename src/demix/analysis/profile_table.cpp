// The profiles as a table (the columns of docs/analysis.md, "Profiles"), its CSV, and the
// space–time map: consecutive time windows, one table per window stacked with a leading t column.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "demix/analysis/profiles.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

Table profile_table(const Profiles& p) {
  Table t;
  std::vector<std::string>& head = t.head;
  if (p.grid) {
    for (const std::string& a : {p.axis1_name, p.axis2_name})
      for (const char* c : {"_lo", "_hi", "_center"}) head.push_back(a + c);
    head.push_back("f_mix");
  } else {
    head = {"bin_lo", "bin_hi", "bin_center", "f_mix"};
  }
  for (const auto& s : p.species) head.push_back("f_" + s.name);
  for (const auto& s : p.species) head.push_back("phi_" + s.name);
  for (const char* c : {"u", "v", "w"}) head.push_back(std::string(c) + "_mix");
  for (const auto& s : p.species)
    for (const char* c : {"u", "v", "w"}) head.push_back(std::string(c) + "_" + s.name);
  for (const char* c : kCorrNames) head.push_back(std::string(c) + "_mix");
  for (const auto& s : p.species)
    for (const char* c : kCorrNames) head.push_back(std::string(c) + "_" + s.name);
  head.push_back("T_mix");
  for (const auto& s : p.species) head.push_back("T_" + s.name);
  for (const auto& s : p.species)
    for (const char* c : {"u", "v", "w"}) head.push_back(fmt::format("flux_{}_{}", c, s.name));
  for (const char* c : kSymNames) head.push_back(fmt::format("sigma_k_{}", c));
  for (const auto& s : p.species) head.push_back("sigma_k_yy_" + s.name);
  for (const auto& s : p.species) head.push_back("psi_k_" + s.name);
  for (const auto& s : p.species) head.push_back("R_k_" + s.name);
  if (p.have_contacts) {
    head.push_back("Z");
    for (const char* c : kSymNames) head.push_back(fmt::format("sigma_c_{}", c));
    for (const auto& s : p.species) head.push_back("sigma_c_yy_" + s.name);
    for (const auto& s : p.species) head.push_back("psi_c_" + s.name);
    for (const auto& s : p.species) head.push_back("R_c_" + s.name);
  }
  for (const auto& [name, col] : p.extra) head.push_back(name);
  // After every other column, so that adding the pair split moved none of them.
  for (const auto& q : p.pair_sigma_c) head.push_back("sigma_c_yy_" + q.name);
  // Then the pair columns under Fig 6.6a's names (two species only), again appended at the end.
  for (const auto& q : p.size_pair_sigma_c) head.push_back("sigma_c_yy_" + q.name);
  for (std::size_t k = 0; k < p.center.size(); ++k) {
    std::vector<double> row{p.lo[k], p.hi[k], p.center[k]};
    if (p.grid) {
      row.push_back(p.lo2[k]);
      row.push_back(p.hi2[k]);
      row.push_back(p.center2[k]);
    }
    row.push_back(p.mix.f[k]);
    for (const auto& s : p.species) row.push_back(s.f[k]);
    for (const auto& s : p.species) row.push_back(s.phi[k]);
    for (double v : p.mix.vel[k]) row.push_back(v);
    for (const auto& s : p.species)
      for (double v : s.vel[k]) row.push_back(v);
    for (double v : p.mix.corr[k]) row.push_back(v);
    for (const auto& s : p.species)
      for (double v : s.corr[k]) row.push_back(v);
    row.push_back(p.mix.T[k]);
    for (const auto& s : p.species) row.push_back(s.T[k]);
    for (const auto& s : p.species)
      for (double v : s.flux[k]) row.push_back(v);
    for (double v : p.mix.sigma_k[k]) row.push_back(v);
    for (const auto& s : p.species) row.push_back(s.sigma_k[k][1]);
    for (const auto& s : p.species) row.push_back(s.psi_k[k]);
    for (const auto& s : p.species) row.push_back(s.R_k[k]);
    if (p.have_contacts) {
      row.push_back(p.Z[k]);
      for (double v : p.mix.sigma_c[k]) row.push_back(v);
      for (const auto& s : p.species) row.push_back(s.sigma_c[k][1]);
      for (const auto& s : p.species) row.push_back(s.psi_c[k]);
      for (const auto& s : p.species) row.push_back(s.R_c[k]);
    }
    for (const auto& [name, col] : p.extra) row.push_back(col[k]);
    for (const auto& q : p.pair_sigma_c) row.push_back(q.sigma_c[k][1]);
    for (const auto& q : p.size_pair_sigma_c) row.push_back(q.sigma_c[k][1]);
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_csv(const Table& t, const std::string& path) { write_file_atomically(path, table_csv_text(t)); }

void write_profiles_csv(const Profiles& p, const std::string& path) { write_csv(profile_table(p), path); }

std::vector<TimeWindow> time_windows(const Dataset& d, double t_from, double t_to, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError(fmt::format("--window {}: must be > 0", dt));
  if (d.frames.empty()) throw InputError(fmt::format("{}: no frames", d.source));
  const double t0 = std::isfinite(t_from) ? t_from : d.frames.front().time;
  const double t1 = std::isfinite(t_to) ? t_to : d.frames.back().time;
  if (!(t1 >= t0)) throw InputError(fmt::format("time span [{}, {}] is empty", t0, t1));
  const double nw = std::max(1.0, std::ceil((t1 - t0) / dt - 1e-9));
  if (nw > 1e6) throw InputError(fmt::format("--window {}: {} windows in [{}, {}], too many", dt, nw, t0, t1));
  const double eps = 1e-9 * dt;
  std::vector<TimeWindow> w;
  const int n = static_cast<int>(nw);
  for (int k = 0; k < n; ++k) {
    TimeWindow x;
    x.from = k == 0 ? t0 - eps : t0 + k * dt - eps;
    x.last = k == n - 1;
    x.to = x.last ? std::max(t1, t0 + (k + 1) * dt) : t0 + (k + 1) * dt - eps;
    x.centre = t0 + (k + 0.5) * dt;
    w.push_back(x);
  }
  return w;
}

Table window_map(const Dataset& d, const ProfileOptions& o, double dt, std::ostream& notes) {
  Table map;
  bool first = true;
  for (const TimeWindow& w : time_windows(d, o.t_from, o.t_to, dt)) {
    ProfileOptions ow = o;
    ow.t_from = w.from;
    ow.t_to = w.to;
    ow.t_to_exclusive = !w.last;
    ow.all_species = true;
    const bool any = std::any_of(d.frames.begin(), d.frames.end(), [&](const Frame& f) {
      return f.time >= ow.t_from && (ow.t_to_exclusive ? f.time < ow.t_to : f.time <= ow.t_to);
    });
    if (!any) {
      notes << fmt::format("demix analyze: window {} <= t {} {} s has no frame; skipped\n", w.centre - 0.5 * dt,
                           w.last ? "<=" : "<", w.centre + 0.5 * dt);
      continue;
    }
    Table t = profile_table(compute_profiles(d, ow));
    t.head.insert(t.head.begin(), "t");
    if (first) {
      map.head = t.head;
      first = false;
    } else if (t.head != map.head) {
      throw InputError(
          fmt::format("{}: the window at t = {} s has other columns than the first ({} vs {}); are "
                      "contacts in some frames only?",
                      d.source, w.centre, t.head.size(), map.head.size()));
    }
    for (auto& row : t.rows) {
      row.insert(row.begin(), w.centre);
      map.rows.push_back(std::move(row));
    }
  }
  if (first) throw InputError(fmt::format("{}: no window of {} s has a frame", d.source, dt));
  return map;
}

}  // namespace demix::analysis
