// Readers for LAMMPS/LIGGGHTS text dumps: `dump custom` atoms and local contact dumps (SPEC §3.2a).
#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string_view>
#include <unordered_map>

#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

namespace {

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && (s[k] == ' ' || s[k] == '\t' || s[k] == '\r')) ++k;
    const std::size_t b = k;
    while (k < s.size() && s[k] != ' ' && s[k] != '\t' && s[k] != '\r') ++k;
    if (k > b) out.push_back(s.substr(b, k - b));
  }
  return out;
}

/// Line-by-line reader that knows where it is, for error messages.
class TextReader {
 public:
  TextReader(const std::string& path, const char* kind) : path_(path), kind_(kind), in_(path) {
    if (!in_) throw InputError(fmt::format("{}: cannot open", path));
  }
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_no_;
    return true;
  }
  /// The next line; end of file is an error (the file is truncated).
  std::string& need(const char* what) {
    if (!next(line_)) {
      ++line_no_;  // the line that is missing
      fail(fmt::format("file ends where {} was expected (truncated file?)", what));
    }
    return line_;
  }
  [[noreturn]] void fail(const std::string& what) const {
    if (frame_ >= 0) {
      throw InputError(
          fmt::format("{}: {} frame {} (timestep {}), line {}: {}", path_, kind_, frame_, step_, line_no_, what));
    }
    throw InputError(fmt::format("{}: line {}: {}", path_, line_no_, what));
  }
  double number(std::string_view tok, const char* what) const {
    double v = 0;
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (!tok.empty() && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) fail(fmt::format("{}: '{}' is not a number", what, tok));
    if (!std::isfinite(v)) fail(fmt::format("{}: '{}' is not finite", what, tok));
    return v;
  }
  std::int64_t integer(std::string_view tok, const char* what) const {
    std::int64_t v = 0;
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) {
      // LAMMPS may write integers of float columns as "3.0"; accept integral values.
      const double d = number(tok, what);
      if (d != std::floor(d) || std::fabs(d) > 9e15) fail(fmt::format("{}: '{}' is not an integer", what, tok));
      return static_cast<std::int64_t>(d);
    }
    return v;
  }
  void set_frame(int frame, std::int64_t step) {
    frame_ = frame;
    step_ = step;
  }
  int line() const { return line_no_; }

 private:
  std::string path_;
  const char* kind_;
  std::ifstream in_;
  std::string line_;
  int line_no_ = 0;
  int frame_ = -1;
  std::int64_t step_ = 0;
};

/// Reads "ITEM: TIMESTEP", the count and box items up to the "ITEM: ATOMS/ENTRIES" header.
/// Returns false at a clean end of file.
struct FrameHeader {
  std::int64_t step = 0;
  std::int64_t count = 0;
  Box box;
  std::vector<std::string_view> columns;
  std::string header_line;
};

bool read_header(TextReader& r, const char* count_item, const char* data_item, FrameHeader& h, int frame) {
  std::string line;
  do {
    if (!r.next(line)) return false;
  } while (split(line).empty());
  r.set_frame(frame, 0);
  if (line.rfind("ITEM: TIMESTEP", 0) != 0) r.fail(fmt::format("expected 'ITEM: TIMESTEP', found '{}'", line));
  {
    const auto t = split(r.need("the timestep"));
    if (t.size() != 1) r.fail("expected one timestep number");
    h.step = r.integer(t[0], "timestep");
  }
  r.set_frame(frame, h.step);
  bool have_count = false;
  for (;;) {
    std::string& item = r.need("an ITEM line");
    if (item.rfind("ITEM: ", 0) != 0) r.fail(fmt::format("expected an ITEM line, found '{}'", item));
    if (item.rfind(count_item, 0) == 0) {
      const auto t = split(r.need("the count"));
      if (t.size() != 1) r.fail("expected one number");
      h.count = r.integer(t[0], "count");
      if (h.count < 0) r.fail("negative count");
      have_count = true;
    } else if (item.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      std::vector<std::string> flags;  // copied: the next lines overwrite `item`
      for (const auto& f : split(std::string_view(item).substr(16))) flags.emplace_back(f);
      for (const auto& f : flags) {
        if (f == "xy" || f == "xz" || f == "yz") r.fail("triclinic box: demix analyses orthogonal boxes only");
      }
      h.box.known = true;
      for (int k = 0; k < 3; ++k) {
        const auto t = split(r.need("box bounds"));
        if (t.size() == 3) r.fail("triclinic box (three numbers per bound line): demix analyses orthogonal boxes only");
        if (t.size() != 2) r.fail("expected 'lo hi'");
        h.box.lo[k] = r.number(t[0], "box bound");
        h.box.hi[k] = r.number(t[1], "box bound");
        if (!(h.box.hi[k] > h.box.lo[k])) r.fail("box bound hi <= lo");
        h.box.periodic[static_cast<std::size_t>(k)] = flags.size() == 3 && flags[static_cast<std::size_t>(k)] == "pp";
      }
    } else if (item.rfind(data_item, 0) == 0) {
      if (!have_count) r.fail(fmt::format("'{}' before the count item", data_item));
      h.header_line = item;
      break;
    } else {
      r.fail(fmt::format("unexpected item '{}'", item));
    }
  }
  return true;
}

}  // namespace

Dataset read_lammps_dump(const std::string& path, const DumpOptions& opt) {
  TextReader r(path, opt.liggghts ? "LIGGGHTS dump" : "LAMMPS dump");
  Dataset d;
  d.source = path;
  std::vector<std::vector<int>> types;  // per frame, before they become species indices
  std::set<int> all_types;
  FrameHeader h;
  for (int frame = 0;; ++frame) {
    h = FrameHeader{};
    if (!read_header(r, "ITEM: NUMBER OF ATOMS", "ITEM: ATOMS", h, frame)) break;
    const auto cols = split(std::string_view(h.header_line).substr(11));
    std::map<std::string_view, std::size_t> at;
    for (std::size_t k = 0; k < cols.size(); ++k) at.emplace(cols[k], k);  // first of duplicates wins
    auto col = [&](std::initializer_list<std::string_view> names) -> long {
      for (const auto& n : names) {
        const auto it = at.find(n);
        if (it != at.end()) return static_cast<long>(it->second);
      }
      return -1;
    };
    const long c_id = col({"id"}), c_type = col({"type"}), c_r = col({"radius"}), c_d = col({"diameter"});
    long c_x[3] = {col({"x"}), col({"y"}), col({"z"})};
    bool unwrapped = false, scaled = false;
    if (c_x[0] < 0) {
      c_x[0] = col({"xu"}), c_x[1] = col({"yu"}), c_x[2] = col({"zu"});
      unwrapped = c_x[0] >= 0;
    }
    if (c_x[0] < 0) {
      c_x[0] = col({"xs"}), c_x[1] = col({"ys"}), c_x[2] = col({"zs"});
      scaled = c_x[0] >= 0;
    }
    (void)unwrapped;
    const long c_v[3] = {col({"vx"}), col({"vy"}), col({"vz"})};
    const long c_w[3] = {col({"omegax"}), col({"omegay"}), col({"omegaz"})};
    std::string missing;
    if (c_id < 0) missing += " id";
    if (c_type < 0) missing += " type";
    if (c_r < 0 && c_d < 0) missing += " radius";
    for (int k = 0; k < 3; ++k) {
      if (c_x[k] < 0) missing += fmt::format(" {}", "xyz"[k]);
      if (c_v[k] < 0 && opt.require_velocity) missing += fmt::format(" v{}", "xyz"[k]);
    }
    if (!missing.empty()) {
      r.fail(fmt::format("the ATOMS columns lack{} (need id type radius x y z{})", missing,
                         opt.require_velocity ? " vx vy vz" : ""));
    }
    const bool have_v = c_v[0] >= 0 && c_v[1] >= 0 && c_v[2] >= 0;
    if (scaled && !h.box.known) r.fail("scaled coordinates without a box");
    const bool have_w = c_w[0] >= 0 && c_w[1] >= 0 && c_w[2] >= 0;
    Frame f;
    f.step = h.step;
    f.time = opt.dt > 0 ? static_cast<double>(h.step) * opt.dt : static_cast<double>(h.step);
    const auto n = static_cast<std::size_t>(h.count);
    f.id.resize(n);
    f.radius.resize(n);
    f.pos.resize(n);
    f.vel.resize(n);
    f.omega.assign(n, Vec3{});
    f.motion.assign(n, -1);
    std::vector<int> t(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto tok = split(r.need("an atom line"));
      if (tok.size() != cols.size())
        r.fail(fmt::format("atom line has {} values, the header names {} columns", tok.size(), cols.size()));
      auto val = [&](long c, const char* what) { return r.number(tok[static_cast<std::size_t>(c)], what); };
      f.id[i] = r.integer(tok[static_cast<std::size_t>(c_id)], "id");
      t[i] = static_cast<int>(r.integer(tok[static_cast<std::size_t>(c_type)], "type"));
      f.radius[i] = c_r >= 0 ? val(c_r, "radius") : 0.5 * val(c_d, "diameter");
      if (!(f.radius[i] > 0)) r.fail(fmt::format("atom {} has radius {}", f.id[i], f.radius[i]));
      for (int k = 0; k < 3; ++k) {
        double x = val(c_x[k], "position");
        if (scaled) x = h.box.lo[k] + x * h.box.length(k);
        f.pos[i][k] = x;
        f.vel[i][k] = have_v ? val(c_v[k], "velocity") : 0.0;
        if (have_w) f.omega[i][k] = val(c_w[k], "angular velocity");
      }
      if (std::find(opt.fixed_types.begin(), opt.fixed_types.end(), t[i]) != opt.fixed_types.end()) f.motion[i] = 0;
      all_types.insert(t[i]);
    }
    if (frame == 0) {
      d.box = h.box;
    } else if (h.box.periodic != d.box.periodic) {
      r.fail("periodicity differs from the first frame");
    } else {
      // Keep the box of the first frame for bins; a changing periodic length is not supported.
      for (int k = 0; k < 3; ++k) {
        if (d.box.periodic[static_cast<std::size_t>(k)] &&
            std::fabs(h.box.length(k) - d.box.length(k)) > 1e-9 * d.box.length(k))
          r.fail("the periodic box length changes between frames");
      }
    }
    types.push_back(std::move(t));
    d.frames.push_back(std::move(f));
  }
  if (d.frames.empty()) throw InputError(fmt::format("{}: no frames (empty file?)", path));
  std::map<int, int> index;
  for (int t : all_types) {
    index[t] = static_cast<int>(d.species_names.size());
    const auto it = opt.type_names.find(t);
    d.species_names.push_back(it != opt.type_names.end() ? it->second : std::to_string(t));
  }
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    Frame& f = d.frames[k];
    f.species.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) f.species[i] = index[types[k][i]];
  }
  return d;
}

ContactColumns parse_contact_columns(const std::string& text) {
  ContactColumns c;
  c.id_i = c.id_j = c.force = c.fn = c.ft = c.dx = c.branch = c.point = 0;
  std::size_t b = 0;
  while (b <= text.size()) {
    std::size_t e = text.find(',', b);
    if (e == std::string::npos) e = text.size();
    const std::string item = text.substr(b, e - b);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError(fmt::format("--contact-columns: '{}' is not name=column", item));
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    int v = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (r.ec != std::errc() || r.ptr != value.data() + value.size() || v < 1)
      throw InputError(fmt::format("--contact-columns: '{}': the column must be a number >= 1", item));
    int* slot = name == "id_i"     ? &c.id_i
                : name == "id_j"   ? &c.id_j
                : name == "force"  ? &c.force
                : name == "fn"     ? &c.fn
                : name == "ft"     ? &c.ft
                : name == "dx"     ? &c.dx
                : name == "branch" ? &c.branch
                : name == "point"  ? &c.point
                                   : nullptr;
    if (!slot)
      throw InputError(
          fmt::format("--contact-columns: unknown name '{}'; allowed: id_i id_j force fn ft dx branch point", name));
    *slot = v;
    b = e + 1;
  }
  if (!c.id_i || !c.id_j) throw InputError("--contact-columns: id_i and id_j are required");
  if (!c.force && !(c.fn && c.ft)) throw InputError("--contact-columns: give force, or fn and ft");
  if (c.force && (c.fn || c.ft)) throw InputError("--contact-columns: give force or fn+ft, not both");
  if (!c.dx == !c.branch)
    throw InputError("--contact-columns: give exactly one of dx (x_i - x_j) and branch (x_j - x_i)");
  return c;
}

void read_lammps_contacts(const std::string& path, const ContactColumns& cols, Dataset& atoms) {
  TextReader r(path, "contact dump");
  std::map<std::int64_t, Frame*> by_step;
  for (Frame& f : atoms.frames) by_step[f.step] = &f;
  int needed = std::max({cols.id_i, cols.id_j});
  for (int c : {cols.force, cols.fn, cols.ft, cols.dx, cols.branch, cols.point}) {
    if (c) needed = std::max(needed, c + 2);
  }
  FrameHeader h;
  for (int frame = 0;; ++frame) {
    h = FrameHeader{};
    if (!read_header(r, "ITEM: NUMBER OF ENTRIES", "ITEM: ENTRIES", h, frame)) break;
    const auto it = by_step.find(h.step);
    if (it == by_step.end())
      r.fail(fmt::format("timestep {} is not a frame of the atom dump {}", h.step, atoms.source));
    Frame& f = *it->second;
    if (f.has_contacts) r.fail(fmt::format("timestep {} appears twice", h.step));
    const std::size_t ncols = split(std::string_view(h.header_line).substr(13)).size();
    if (ncols < static_cast<std::size_t>(needed))
      r.fail(fmt::format("the entries have {} columns, the column map needs {}", ncols, needed));
    std::unordered_map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < f.size(); ++i) index[f.id[i]] = i;
    std::set<std::pair<std::int64_t, std::int64_t>> seen;
    f.has_contacts = true;
    for (std::int64_t k = 0; k < h.count; ++k) {
      const auto tok = split(r.need("a contact line"));
      if (tok.size() != ncols)
        r.fail(fmt::format("contact line has {} values, the header names {}", tok.size(), ncols));
      auto v3 = [&](int c, const char* what) {
        const auto b = static_cast<std::size_t>(c - 1);
        return Vec3{r.number(tok[b], what), r.number(tok[b + 1], what), r.number(tok[b + 2], what)};
      };
      Contact c;
      c.id_i = r.integer(tok[static_cast<std::size_t>(cols.id_i - 1)], "id_i");
      c.id_j = r.integer(tok[static_cast<std::size_t>(cols.id_j - 1)], "id_j");
      c.force = cols.force ? v3(cols.force, "force") : v3(cols.fn, "normal force") + v3(cols.ft, "tangential force");
      c.branch = cols.branch ? v3(cols.branch, "branch vector") : -v3(cols.dx, "dx");
      const auto ii = index.find(c.id_i), jj = index.find(c.id_j);
      if (ii == index.end() || jj == index.end())
        r.fail(fmt::format("contact {}-{}: atom {} is not in the atom dump's frame", c.id_i, c.id_j,
                           ii == index.end() ? c.id_i : c.id_j));
      const std::pair<std::int64_t, std::int64_t> key{std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)};
      if (!seen.insert(key).second) continue;  // the same pair from the other side
      if (cols.point) {
        c.point = v3(cols.point, "contact point");
      } else {
        // Middle of the overlap on the line of centres, as our engine writes it.
        const double ri = f.radius[ii->second], rj = f.radius[jj->second];
        const double l = norm(c.branch);
        const double s = l > 0 ? (ri - 0.5 * (ri + rj - l)) / l : 0.5;
        c.point = f.pos[ii->second] + s * c.branch;
      }
      f.contacts.push_back(c);
    }
  }
  for (const Frame& f : atoms.frames) {
    if (!f.has_contacts)
      throw InputError(fmt::format("{}: no contacts for timestep {} of the atom dump {} (the steps must match)", path,
                                   f.step, atoms.source));
  }
}

}  // namespace demix::analysis
