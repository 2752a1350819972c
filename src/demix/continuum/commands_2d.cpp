#include "demix/continuum/commands_2d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "demix/continuum/fit_json.hpp"
#include "demix/continuum/projection.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"
#include "demix/fit/report.hpp"

namespace demix::continuum {

namespace {

/// Throws unless the grid of the analyze file `file` (from its bin edges and centres) is `want`,
/// the [grid] of the configuration (`where`: its FILE:LINE).
void check_same_grid(const Grid2D& have, const Grid2D& want, const std::string& file, const std::string& where) {
  const double tol = 1e-9 * std::max({std::abs(want.x_max - want.x_min), std::abs(want.z_max - want.z_min)});
  if (have.geometry == want.geometry && have.nx == want.nx && have.nz == want.nz &&
      std::abs(have.x_min - want.x_min) <= tol && std::abs(have.x_max - want.x_max) <= tol &&
      std::abs(have.z_min - want.z_min) <= tol && std::abs(have.z_max - want.z_max) <= tol)
    return;
  auto name = [](const Grid2D& g) {
    return fmt::format("{} x [{}, {}] nx = {}, z [{}, {}] nz = {}",
                       g.geometry == Geometry::planar ? "planar" : "axisymmetric", g.x_min, g.x_max, g.nx, g.z_min,
                       g.z_max, g.nz);
  };
  throw InputError(
      fmt::format("{}: the cells of '{}' ({}) are not those of [grid] ({}): give the grid "
                  "the analyze file was binned on",
                  where, file, name(have), name(want)));
}

/// The cells of `demix analyze --grid y,z` (planar) or `r,z` (axisymmetric): σ^k (default
/// sigma_k_yy), ρ = ρ_m f_mix and the mean flow ((v_mix, w_mix) for y–z, (u_r, w_mix) for r–z)
/// unless flow = false. A space-time map (--window: a column t) gives its time averages, exactly
/// as fit2d takes them; `layout` receives the file's layout.
Fields2D grid_fields(const Solve2dConfig& c, GridMapLayout& layout) {
  const Grid2D& g = c.grid;
  const Fields2DSource& s = c.fields;
  FieldColumns cols = FieldColumns::analyze(g.geometry == Geometry::planar ? "y" : "r", s.sigma);
  cols.velocity = s.flow;
  layout.grid = g;
  layout.x_center = g.geometry == Geometry::planar ? "y_center" : "r_center";
  if (CsvTable::read(s.path).has("t")) {
    layout = grid_map_layout(s.path);
    check_same_grid(layout.grid, g, s.path, s.grid_where);
    return fields_from_grid_map(s.path, layout, s.rho_material, cols);
  }
  return read_fields_csv(s.path, g, s.rho_material, cols);
}

/// σ^k = sigma(x_i) and ρ = rho(x_i) at the cell centres x_i, the same at every height, no flow.
template <class Sigma, class Rho>
Fields2D uniform_in_z(const Grid2D& g, Sigma sigma, Rho rho) {
  Fields2D f;
  const double dx = (g.x_max - g.x_min) / g.nx;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_min + (i + 0.5) * dx;
      f.sigma_k.push_back(sigma(x));
      f.rho.push_back(rho(x));
    }
  return f;
}

/// The fields of the [fields] source, before projection and mobility.
Fields2D source_fields(const Solve2dConfig& c, GridMapLayout& layout) {
  const Grid2D& g = c.grid;
  const Fields2DSource& s = c.fields;
  switch (s.kind) {
    case Fields2DSource::Kind::file:
      return read_fields_csv(s.path, g, s.rho_material);
    case Fields2DSource::Kind::grid:
      return grid_fields(c, layout);
    case Fields2DSource::Kind::profile: {
      // A DEM profile along x (y in the chute or the parallel cell; r in the circular one):
      // σ^k_yy and ρ = ρ_m f_mix interpolated to the cell centres.
      ProfileArgs pa;
      pa.profile = s.path;
      pa.rho_material = s.rho_material;
      const StressProfile prof = pa.make();
      return uniform_in_z(
          g, [&](double x) { return prof.sigma(x); }, [&](double x) { return prof.rho(x); });
    }
    case Fields2DSource::Kind::sigma_k_exp:
      break;
  }
  // Analytic: σ^k = A exp(B |x − x_c|) (x_c the centre of the x range), constant ρ.
  const double xc = 0.5 * (g.x_min + g.x_max), a = s.sigma_exp[0], b = s.sigma_exp[1], rho = s.rho;
  return uniform_in_z(
      g, [&](double x) { return a * std::exp(b * std::abs(x - xc)); }, [&](double) { return rho; });
}

/// The frames of the output: at 0, t_out, 2 t_out, …, or with t_first at 0, t_first,
/// t_first + t_out, …; t_end always the last. Calls `frame` after advancing `integ` to each.
template <class Frame>
void integrate_frames(Integrator& integ, const Time2D& t, Frame frame) {
  frame();
  const long frames = t.has_first
                          ? 1 + static_cast<long>(std::floor((t.t_end - t.t_first) / t.t_out * (1.0 + 1e-12) + 1e-12))
                          : static_cast<long>(std::floor(t.t_end / t.t_out * (1.0 + 1e-12)));
  for (long k = 1; k <= frames; ++k) {
    integ.advance_to(std::min(
        t.t_end, t.has_first ? t.t_first + static_cast<double>(k - 1) * t.t_out : static_cast<double>(k) * t.t_out));
    frame();
  }
  if (integ.time() < t.t_end * (1.0 - 1e-12)) {
    integ.advance_to(t.t_end);
    frame();
  }
}

}  // namespace

void apply_mobility(const std::string& mode, const std::string& option, const std::string& path,
                    const GridMapLayout& layout, Fields2D& fields, nlohmann::json& out) {
  check_mobility(mode, option);
  out["mobility"] = mode;
  if (mode != "shear") return;
  ShearMobility m = shear_mobility_from_grid_map(path, layout);
  fields.mobility = std::move(m.w);
  out["shear_rate_max"] = m.rate_max;
}

Fields2D load_fields(const Solve2dConfig& c, nlohmann::json& report) {
  GridMapLayout layout;
  Fields2D fields = source_fields(c, layout);
  const auto cells = static_cast<std::size_t>(c.grid.nx) * static_cast<std::size_t>(c.grid.nz);
  if (fields.sigma_k.size() != cells) throw InputError(fmt::format("{}: fields do not match the grid", c.file));
  report["flow"] = !fields.ux.empty() ? "cells" : "none";
  if (c.fields.project_flow && !fields.ux.empty()) {
    const FlowProjection pr = project_fields_flow(c.grid, fields);
    report["flow"] = "projected";
    report["projection"] = projection_json(pr);
    std::cerr << fmt::format(
        "solve2d: flow projection removed {:.4g} of the mean flow (||grad p|| / ||u||, the projection "
        "norm); max cell divergence / max face flux {:.3g} before, {:.3g} after\n",
        pr.removed_fraction, pr.divergence_before, pr.divergence_after);
  }
  // Optional mobility w = γ̇/γ̇_max of the grid's streamwise flow, scaling D and s_g (as fit2d).
  const std::string grid_file = c.fields.kind == Fields2DSource::Kind::grid ? c.fields.path : "";
  apply_mobility(c.fields.mobility, "--mobility", grid_file, layout, fields, report);
  return fields;
}

void solve2d_command(const Solve2dConfig& c, std::ostream& out) {
  nlohmann::json report;
  const Fields2D fields = load_fields(c, report);
  const Grid2D& g = c.grid;
  const Model2D model(g, fields, c.model);
  Integrator integ(model.system(), std::vector<double>(model.system().cells(), c.phi0), c.time.integrator);
  std::ostringstream csv;
  csv << "t,x,z,phi_l,phi_s\n";
  double phi_lo = std::numeric_limits<double>::infinity(), phi_hi = -phi_lo;
  const double m0 = total_mass(model.system(), integ.phi());
  integrate_frames(integ, c.time, [&] {
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const double v = integ.phi()[model.index(i, k)];
        phi_lo = std::min(phi_lo, v);
        phi_hi = std::max(phi_hi, v);
        csv << format17(integ.time()) << ',' << format17(model.x_centres()[static_cast<std::size_t>(i)]) << ','
            << format17(model.z_centres()[static_cast<std::size_t>(k)]) << ',' << format17(v) << ','
            << format17(1.0 - v) << '\n';
      }
  });
  write_file_atomically(c.out, csv.str());
  const double dm = (total_mass(model.system(), integ.phi()) - m0) / m0;
  out << fmt::format("2-D {} x {} to t = {} s; relative mass change {:.3g}\n", g.nx, g.nz, c.time.t_end, dm);
  if (!c.report.empty()) {
    report["relative_mass_change"] = dm;
    report["phi_min"] = phi_lo;  // over all frames written
    report["phi_max"] = phi_hi;
    write_file_atomically(c.report, report.dump(2) + "\n");
  }
}

nlohmann::json fit2d_command(const Fit2dArgs& a) {
  a.keys.require("--map", "the analyze --grid r,z|y,z --window map CSV");
  a.keys.require("--species", "the species whose phi_<species> the model describes (the large one)");
  a.keys.require("--q0", "the starting q, s");
  a.keys.require("--D0", "the starting D, m^2/s");
  a.start.check();
  a.start.check_dt();
  if (a.flow != "projected" && a.flow != "raw" && a.flow != "none")
    throw InputError(fmt::format("--flow '{}' is unknown; allowed: projected, raw, none", a.flow));
  check_mobility(a.mobility, "--mobility");
  const GridMapLayout layout = grid_map_layout(a.map);
  const bool axi = layout.grid.geometry == Geometry::axisymmetric;
  const Map2D map = read_grid_map(a.map, layout, "phi_" + a.species);
  // ρ, σ^k and the mean flow: the map's time averages; the polar (u_r, w) of an r-z grid.
  FieldColumns c = FieldColumns::analyze(axi ? "r" : "y", a.sigma);
  c.velocity = a.flow != "none";
  Fit2DSetup s;
  s.grid = layout.grid;
  s.fields = fields_from_grid_map(a.map, layout, a.rho_material, c);
  nlohmann::json out;
  out["flow"] = c.velocity ? "cells" : "none";
  if (a.flow == "projected") {
    out["flow"] = "projected";
    out["projection"] = projection_json(project_fields_flow(s.grid, s.fields));
  }
  // Optional mobility w = γ̇/γ̇_max scaling D and s_g (model2d.hpp), as solve2d.
  apply_mobility(a.mobility, "--mobility", a.map, layout, s.fields, out);
  s.phi0 = a.start.phi0;
  s.from_first_frame = a.start.first_frame;
  s.q0 = a.q0;
  s.d0 = a.d0;
  s.s0 = a.s0;
  s.fit_gravity = a.fit_gravity;
  s.integrator.dt_max = a.start.dt;
  s.bootstrap = a.boot.options();
  const Fit2DResult r = fit_map2d(map, s);
  add_fit_json(out, r, a.start.first_frame, "continuum fit2d");
  nlohmann::json corr = nlohmann::json::array();  // of the raw optimum, as the covariance
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    nlohmann::json jc = nlohmann::json::array();
    for (std::size_t j = 0; j < r.names.size(); ++j)
      jc.push_back(fit::number_or_null(r.covariance[i][j] / (r.raw_std_errors[i] * r.raw_std_errors[j])));
    corr.push_back(jc);
  }
  if (!a.fit_gravity) out["s_g"] = a.s0;  // fixed
  out["correlation"] = corr;
  out["baseline_rms"] = r.baseline_rms;
  out["frames"] = map.times.size();
  out["grid"] = {{"geometry", axi ? "axisymmetric" : "planar"},
                 {"x", {s.grid.x_min, s.grid.x_max}},
                 {"nx", s.grid.nx},
                 {"z", {s.grid.z_min, s.grid.z_max}},
                 {"nz", s.grid.nz}};
  out["sigma_column"] = a.sigma;
  add_bootstrap_json(out, r.names, r.bootstrap, s.bootstrap);
  if (!a.residuals.empty()) {
    write_file_atomically(a.residuals, residual_csv2d(s.grid, map, r.model));
    out["residuals_file"] = a.residuals;
  }
  return out;
}

}  // namespace demix::continuum
