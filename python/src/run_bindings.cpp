// demix.open(path) → a run: the particles of our run directory / snapshots.h5 or of a LAMMPS or
// LIGGGHTS dump, read once, and every analysis of `demix analyze` on them, returned as dicts of
// numpy arrays keyed by the CSV column names of the command (docs/python.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "analyze_input.hpp"
#include "bindings.hpp"
#include "convert.hpp"
#include "demix/analysis/derived_commands.hpp"
#include "demix/analysis/profile_fits.hpp"
#include "profile_request.hpp"

namespace demix::python {

namespace fs = std::filesystem;

namespace {

/// A folder for the files a derived analysis writes, removed when the call returns.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    for (int attempt = 0; attempt < 100; ++attempt) {
      path_ = fs::temp_directory_path() / ("demix-py-" + std::to_string(rd()));
      if (fs::create_directory(path_)) return;
    }
    throw std::runtime_error("cannot create a scratch folder under " + fs::temp_directory_path().string());
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] std::string file(const char* name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

py::object read_json(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return py::module_::import("json").attr("loads")(text.str());
}

/// The time window keywords: from_ (or "from" through **{...}) and to, in s.
void take_window(Options& kw, double& from, double& to) {
  kw.take("from_", from);
  kw.take("from", from);
  kw.take("to", to);
}

}  // namespace

class Run {
 public:
  Run(const std::string& path, py::kwargs kwargs) {
    Options kw(std::move(kwargs), "demix.open");
    in_.input = path;
    in_.type_names_option = "species";
    kw.take("format", in_.format);
    kw.take("species", in_.type_names);
    kw.take("fixed_types", in_.fixed_types);
    kw.take("dt", in_.dt);
    kw.take("box", in_.box);
    kw.take("periodic", in_.periodic);
    kw.take("contacts", in_.contacts);
    kw.take("contact_columns", in_.contact_columns);
    take_window(kw, in_.from, in_.to);
    kw.finish();
    d_ = app::load_analysis_input(in_, &annulus_);
  }

  /// The profiles of `demix analyze` with the same options: {CSV column: array}.
  py::dict profiles(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.profiles");
    app::ProfileRequest r;
    r.annulus = annulus_;
    r.from = in_.from;
    r.to = in_.to;
    kw.take("axis", r.axis);
    kw.take("bins", r.bins);
    kw.take("range", r.range);
    kw.take("grid", r.grid);
    kw.take("bins2", r.bins2);
    kw.take("range2", r.range2);
    kw.take("z_range", r.z_range);
    kw.take("annulus", r.annulus);
    kw.take("center", r.center);
    kw.take("window", r.window);
    kw.take("stress", r.stress);
    kw.take("kernel_width", r.kernel_width);
    kw.take("flow", r.flow);
    kw.take("check_balance", r.check_balance);
    kw.take("gravity", r.gravity);
    kw.take("density", r.density);
    kw.take("include_fixed", r.include_fixed);
    take_window(kw, r.from, r.to);
    kw.finish();
    app::check_profile_request(r);
    std::ostringstream notes;
    const app::ProfileResult res = app::compute_profile_request(d_, r, notes);
    if (!notes.str().empty()) py::module_::import("warnings").attr("warn")(notes.str());
    return table_dict(res.table);
  }

  /// `analyze clusters`: ({column: array}, sizes {column: array} or None).
  py::tuple clusters(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.clusters");
    bool sizes = false;
    kw.take("sizes", sizes);
    ScratchDir dir;
    analysis::DerivedOutput o = output(kw, dir);
    kw.finish();
    analysis::ClustersArgs a;
    if (sizes) a.sizes = dir.file("sizes.csv");
    analysis::clusters_command(d_, o, a);
    return py::make_tuple(csv_dict(o.out), sizes ? py::object(csv_dict(a.sizes)) : py::none());
  }

  /// `analyze index`: ({column: array}, the fit as a dict or None).
  py::tuple index(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.index");
    analysis::IndexArgs a;
    kw.take("axis", a.axis);
    kw.take("bins", a.bins);
    kw.take("range", a.range);
    kw.take("center", a.center);
    kw.take("species", a.species);
    kw.take("fit", a.fit);
    kw.take("t0", a.t0);
    ScratchDir dir;
    analysis::DerivedOutput o = output(kw, dir);
    kw.finish();
    if (!a.fit.empty()) a.json = dir.file("fit.json");
    analysis::check_index_args(a);
    analysis::index_command(d_, o, a);
    return py::make_tuple(csv_dict(o.out), a.fit.empty() ? py::none() : read_json(a.json));
  }

  /// `analyze erf`: ({column: array} per height, the fits as a dict, the ω(r, z) grid).
  py::tuple erf(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.erf");
    analysis::ErfArgs a;
    kw.take("center", a.center);
    kw.take("r_bins", a.r_bins);
    kw.take("r_range", a.r_range);
    kw.take("z_bins", a.z_bins);
    kw.take("z_range", a.z_range);
    kw.take("omega", a.omega);
    kw.take("fill_height", a.fill_height);
    kw.take("split", a.split);
    kw.take("base", a.base);
    ScratchDir dir;
    analysis::DerivedOutput o = output(kw, dir);
    kw.finish();
    a.json = dir.file("fits.json");
    a.grid = dir.file("grid.csv");
    analysis::check_erf_args(a);
    analysis::erf_command(d_, o, a);
    return py::make_tuple(csv_dict(o.out), read_json(a.json), csv_dict(a.grid));
  }

  /// `analyze kinetic`: {column: array}.
  py::dict kinetic(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.kinetic");
    analysis::KineticArgs a;
    kw.take("axis", a.axis);
    kw.take("bins", a.bins);
    kw.take("range", a.range);
    kw.take("small", a.small);
    kw.take("large", a.large);
    kw.take("radii", a.radii);
    kw.take("density", a.density);
    kw.take("restitution", a.restitution);
    kw.take("pressure", a.pressure);
    kw.take("z_range", a.z_range);
    return table_of(kw, a, analysis::check_kinetic_args, analysis::kinetic_command);
  }

  /// `analyze regions`: {column: array}; regions as ["NAME=LO,HI", ...], differences ["A-B", ...].
  py::dict regions(py::kwargs kwargs) const {
    Options kw(std::move(kwargs), "run.regions");
    analysis::RegionsArgs a;
    kw.take("axis", a.axis);
    kw.take("center", a.center);
    kw.take("z_range", a.z_range);
    kw.take("regions", a.regions);
    kw.take("differences", a.differences);
    kw.take("window", a.window);
    return table_of(kw, a, analysis::check_regions_args, analysis::regions_command);
  }

  [[nodiscard]] std::string source() const { return d_.source; }
  [[nodiscard]] std::vector<std::string> species() const { return d_.species_names; }
  [[nodiscard]] std::size_t frame_count() const { return d_.frames.size(); }
  [[nodiscard]] double default_from() const { return in_.from; }
  [[nodiscard]] py::array_t<double> times() const {
    py::array_t<double> t(static_cast<py::ssize_t>(d_.frames.size()));
    for (std::size_t k = 0; k < d_.frames.size(); ++k) t.mutable_data()[k] = d_.frames[k].time;
    return t;
  }
  [[nodiscard]] py::dict box() const {
    py::dict b;
    b["known"] = d_.box.known;
    b["lo"] = std::vector<double>{d_.box.lo.x, d_.box.lo.y, d_.box.lo.z};
    b["hi"] = std::vector<double>{d_.box.hi.x, d_.box.hi.y, d_.box.hi.z};
    b["periodic"] = std::vector<bool>(d_.box.periodic.begin(), d_.box.periodic.end());
    b["sector_angle"] = d_.box.sector_angle;
    return b;
  }

  /// Frame k (negative: from the end) as arrays: id, species, motion, radius, pos, vel, omega.
  [[nodiscard]] py::dict frame(long k) const {
    const long n = static_cast<long>(d_.frames.size());
    if (k < 0) k += n;
    if (k < 0 || k >= n) throw py::index_error("frame " + std::to_string(k) + ": the run has " + std::to_string(n));
    return frame_dict(d_.frames[static_cast<std::size_t>(k)]);
  }

 private:
  /// A derived analysis that writes one table: its checks, the command (the CSV written into a
  /// scratch folder) and the CSV as a dict.
  template <class Args, class Check, class Command>
  py::dict table_of(Options& kw, const Args& a, Check check, Command command) const {
    ScratchDir dir;
    const analysis::DerivedOutput o = output(kw, dir);
    kw.finish();
    check(a);
    command(d_, o, a);
    return csv_dict(o.out);
  }

  /// The output file and the window and prescribed-particle keywords every derived analysis takes.
  analysis::DerivedOutput output(Options& kw, const ScratchDir& dir) const {
    analysis::DerivedOutput o{dir.file("out.csv"), false, in_.from, in_.to};
    kw.take("include_fixed", o.include_fixed);
    take_window(kw, o.from, o.to);
    return o;
  }

  app::AnalysisInput in_;
  std::vector<double> annulus_;
  analysis::Dataset d_;
};

py::dict frame_dict(const analysis::Frame& f) {
  const auto n = static_cast<py::ssize_t>(f.size());
  py::dict out;
  out["time"] = f.time;
  out["step"] = f.step;
  out["id"] = py::array_t<std::int64_t>(n, f.id.data());
  out["species"] = py::array_t<int>(n, f.species.data());
  out["motion"] = py::array_t<int>(n, f.motion.data());
  out["radius"] = py::array_t<double>(n, f.radius.data());
  auto vectors = [n](const std::vector<Vec3>& v) {
    py::array_t<double> a({n, py::ssize_t{3}});
    auto m = a.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(v.size()); ++i)
      for (py::ssize_t c = 0; c < 3; ++c) m(i, c) = v[static_cast<std::size_t>(i)][static_cast<int>(c)];
    return a;
  };
  out["pos"] = vectors(f.pos);
  out["vel"] = vectors(f.vel);
  out["omega"] = vectors(f.omega);
  return out;
}

py::dict profile_fit(const std::string& csv, py::kwargs kwargs) {
  Options kw(std::move(kwargs), "demix.profile_fit");
  analysis::ProfileFitArgs a;
  a.input = csv;
  kw.take("x", a.x);
  kw.take("y", a.y);
  kw.take("minus", a.minus);
  kw.take("model", a.model);
  kw.take("center", a.center);
  kw.take("period", a.period);
  kw.take("range", a.range);
  kw.finish();
  ScratchDir dir;
  a.out = dir.file("fit.json");
  a.curve = dir.file("curve.csv");
  analysis::profile_fit_command(a);
  py::dict out = read_json(a.out);
  out["curve"] = csv_dict(a.curve);
  return out;
}

void bind_runs(py::module_& m) {
  py::class_<Run>(m, "Run", "The particles of a run (ours, LAMMPS or LIGGGHTS) and its analyses")
      .def(py::init<const std::string&, py::kwargs>(), py::arg("path"))
      .def("profiles", &Run::profiles)
      .def("clusters", &Run::clusters)
      .def("index", &Run::index)
      .def("erf", &Run::erf)
      .def("kinetic", &Run::kinetic)
      .def("regions", &Run::regions)
      .def("frame", &Run::frame, py::arg("k"))
      .def_property_readonly("source", &Run::source)
      .def_property_readonly("species", &Run::species)
      .def_property_readonly("frame_count", &Run::frame_count)
      .def_property_readonly("times", &Run::times)
      .def_property_readonly("box", &Run::box)
      .def_property_readonly("default_from", &Run::default_from);
  m.def("profile_fit", &profile_fit, py::arg("csv"));
}

}  // namespace demix::python
