#include "demix/continuum/config_2d.hpp"

#include <fmt/format.h>

#include <limits>
#include <numbers>
#include <tuple>

#include "demix/continuum/config_1d.hpp"
#include "demix/continuum/option_file.hpp"
#include "demix/core/error.hpp"
#include "demix/io/toml_reader.hpp"

namespace demix::continuum {

namespace {

constexpr double kBig = std::numeric_limits<double>::max();

/// Sub-table `key` of `top` with the keys `allowed` (an absent table: empty).
TomlTable section(TomlTable& top, const std::string& key, const std::vector<std::string>& allowed) {
  TomlTable s = top.table(key);  // fails unless a table
  reject_unknown_keys(s, allowed);
  return s;
}

/// An integer key that must be present.
long need_integer(TomlTable& t, const std::string& key, long lo, long hi) {
  if (!t.has(key)) t.fail(key, fmt::format("missing required integer; allowed: {} <= value <= {}", lo, hi));
  return t.integer(key, 0, lo, hi);
}

/// A key holding [min, max] with min < max.
std::pair<double, double> need_range(TomlTable& t, const std::string& key, const char* unit) {
  if (!t.has(key)) t.fail(key, fmt::format("missing required range [min, max] ({})", unit));
  const std::vector<double> v = t.numbers(key, {}, -kBig, kBig);
  if (v.size() != 2 || !(v[0] < v[1]))
    t.fail(key, fmt::format("expected an array of two numbers [min, max] with min < max ({})", unit));
  return {v[0], v[1]};
}

/// [grid]: geometry (planar | axisymmetric), x = [min, max], z = [min, max], nx, nz.
Grid2D parse_grid(TomlTable& t) {
  Grid2D g;
  const std::string geom = t.string("geometry", "planar", {"planar", "axisymmetric"});
  g.geometry = geom == "planar" ? Geometry::planar : Geometry::axisymmetric;
  std::tie(g.x_min, g.x_max) = need_range(t, "x", "m");
  std::tie(g.z_min, g.z_max) = need_range(t, "z", "m");
  g.nx = static_cast<int>(need_integer(t, "nx", 1, 100000));
  g.nz = static_cast<int>(need_integer(t, "nz", 1, 100000));
  return g;
}

/// [model]: q (s, default 0), D (m^2/s, required), phi0 (default 0.5).
void parse_model(TomlTable& t, Solve2dConfig& c) {
  c.model.q = t.number("q", 0.0, -kBig, kBig, "s");
  c.model.diffusivity = t.required_number("D", 0.0, kBig, "m^2/s");
  c.phi0 = t.number("phi0", 0.5, 0.0, 1.0, "-");
}

/// [gravity] (when present): s_g itself (e.g. fit2d's), or s_g = g cos(zeta) / c_D [6.22] from
/// g (default 9.81 m/s^2), incline_deg (default 0) and c_D; 0 without the table.
double parse_gravity(TomlTable& t, bool present) {
  if (!present) return 0.0;
  if (t.has("s_g")) {
    for (const char* key : {"g", "incline_deg", "c_D"})
      if (t.has(key)) t.fail(key, "give either s_g or g, incline_deg and c_D, not both");
    return t.number("s_g", 0.0, -kBig, kBig, "m/s");
  }
  const double deg = t.number("incline_deg", 0.0, -90.0, 90.0, "degrees");
  return gray_thornton_speed(t.number("g", 9.81, 0.0, kBig, "m/s^2"), deg * std::numbers::pi / 180.0,
                             t.required_number("c_D", 0.0, kBig, "1/s"));
}

/// The number of sources of [fields] given (exactly one is allowed).
int fields_sources(const TomlTable& t) {
  return (t.has("file") ? 1 : 0) + (t.has("grid") ? 1 : 0) + (t.has("profile") ? 1 : 0) +
         (t.has("sigma_k_exp") ? 1 : 0);
}

/// The mobility of [fields] (or --mobility, which overrides it): none, or shear with a grid only.
std::string parse_mobility(TomlTable& t, const std::string& cli) {
  const std::string mobility = !cli.empty() ? cli : t.string("mobility", "none", {"none", "shear"});
  check_mobility(mobility, "--mobility");
  if (mobility != "none" && !t.has("grid"))
    throw InputError(
        fmt::format("--mobility {}: only with [fields] grid = \"cells.csv\" (the shear rate "
                    "comes from an analyze --grid file's streamwise velocity)",
                    mobility));
  return mobility;
}

/// The source keys of [fields]: the file of cell values, the analyze grid (with its σ^k column and
/// flow), the profile along x, or the analytic σ^k = A exp(B |x - x_c|) with a constant ρ.
void parse_fields_source(TomlTable& t, const toml::table& root, const TomlTable& top, Fields2DSource& s) {
  using Kind = Fields2DSource::Kind;
  if (t.has("file")) {
    s.kind = Kind::file;
    s.path = t.string("file", "", {});
  } else if (t.has("grid")) {
    s.kind = Kind::grid;
    s.path = t.string("grid", "", {});
    s.sigma = t.string("sigma", "sigma_k_yy", {});
    s.flow = t.boolean("flow", true);
    s.grid_where = top.where(root.at_path("fields.grid").node());
  } else if (t.has("profile")) {
    s.kind = Kind::profile;
    s.path = t.string("profile", "", {});
  } else {
    s.kind = Kind::sigma_k_exp;
    s.sigma_exp = t.numbers("sigma_k_exp", {}, -kBig, kBig);
    if (s.sigma_exp.size() != 2) t.fail("sigma_k_exp", "expected an array of two numbers [A, B] (Pa, 1/m)");
    s.rho = t.required_number("rho", 0.0, kBig, "kg/m^3");
  }
}

/// [fields]: exactly one source, the options that go with it, the mobility and the projection.
Fields2DSource parse_fields(TomlTable& t, const toml::table& root, const TomlTable& top,
                            const std::string& cli_mobility) {
  Fields2DSource s;
  s.rho_material = t.number("rho_material", 2520.0, 0.0, kBig, "kg/m^3");
  const int sources = fields_sources(t);
  if (sources != 1)
    throw InputError(
        fmt::format("{}: [fields] needs exactly one of file = \"fields.csv\" (2-D cell values), "
                    "grid = \"cells.csv\" (analyze --grid y,z or r,z), profile = \"profile.csv\" "
                    "(an analyze profile along x, uniform in z) or sigma_k_exp = [A, B] with rho; "
                    "{} given",
                    top.where(root.get("fields")), sources));
  for (const char* key : {"sigma", "flow", "mobility"})
    if (t.has(key) && !t.has("grid")) t.fail(key, "only with grid = \"cells.csv\" (an analyze --grid file)");
  s.mobility = parse_mobility(t, cli_mobility);
  parse_fields_source(t, root, top, s);
  if (t.has("project_flow") && !t.has("grid") && !t.has("file"))
    t.fail("project_flow", "only with grid = \"cells.csv\" or file = \"fields.csv\" (a mean flow read from cells)");
  // A binned DEM flow is not divergence-free (noise, compaction): project it onto the discretely
  // divergence-free field with no wall flux of the model's face fluxes (default for grid, not file).
  s.project_flow = t.boolean("project_flow", t.has("grid"));
  return s;
}

/// [time]: t_end (required), t_out (default t_end/100), t_first, dt (default t_out/10), scheme.
Time2D parse_time(TomlTable& t) {
  Time2D r;
  r.t_end = t.required_number("t_end", 0.0, kBig, "s");
  if (!(r.t_end > 0.0)) t.fail("t_end", fmt::format("value {} must be > 0 (s)", r.t_end));
  r.t_out = t.number("t_out", r.t_end / 100.0, 0.0, kBig, "s");
  if (!(r.t_out > 0.0)) t.fail("t_out", fmt::format("value {} must be > 0 (s)", r.t_out));
  // Frames at 0, t_out, 2 t_out, …, or with t_first at 0, t_first, t_first + t_out, … (e.g. the
  // window centres of an analyze --window map, fit2d's model times).
  r.has_first = t.has("t_first");
  r.t_first = t.number("t_first", r.t_out, 0.0, kBig, "s");
  if (r.has_first && (!(r.t_first > 0.0) || r.t_first > r.t_end))
    t.fail("t_first", fmt::format("value {} must be > 0 and <= t_end = {} (s)", r.t_first, r.t_end));
  r.integrator.scheme = parse_scheme(t.string("scheme", "bdf2", {"bdf2", "euler"}));
  r.integrator.dt_max = t.number("dt", r.t_out / 10.0, 0.0, kBig, "s");
  if (!(r.integrator.dt_max > 0.0)) t.fail("dt", fmt::format("value {} must be > 0 (s)", r.integrator.dt_max));
  return r;
}

/// [output]: file (or --out, which overrides it; one is required) and the optional report.
void parse_output(TomlTable& t, const std::string& cli_out, Solve2dConfig& c) {
  c.out = !cli_out.empty() ? cli_out : t.string("file", "", {});
  if (c.out.empty()) throw InputError("solve2d: give --out FILE or output.file in the configuration");
  c.report = t.string("report", "", {});
}

}  // namespace

Solve2dConfig load_solve2d_config(const std::string& file, const Solve2dOverrides& cli) {
  const toml::table root = read_config_file(file);
  TomlTable top(root, file, "");
  reject_unknown_keys(top, {"grid", "model", "gravity", "fields", "time", "output"});
  TomlTable tg = section(top, "grid", {"geometry", "x", "nx", "z", "nz"});
  TomlTable tm = section(top, "model", {"q", "D", "phi0"});
  const bool has_gravity = top.has("gravity");
  TomlTable tgr = section(top, "gravity", {"g", "incline_deg", "c_D", "s_g"});
  TomlTable tf = section(
      top, "fields",
      {"file", "grid", "profile", "sigma_k_exp", "rho", "rho_material", "sigma", "flow", "project_flow", "mobility"});
  TomlTable tt = section(top, "time", {"t_end", "t_out", "t_first", "dt", "scheme"});
  TomlTable to = section(top, "output", {"file", "report"});
  Solve2dConfig c;
  c.file = file;
  c.grid = parse_grid(tg);
  parse_model(tm, c);
  c.model.gravity_speed = parse_gravity(tgr, has_gravity);
  c.fields = parse_fields(tf, root, top, cli.mobility);
  c.time = parse_time(tt);
  parse_output(to, cli.out, c);
  return c;
}

}  // namespace demix::continuum
