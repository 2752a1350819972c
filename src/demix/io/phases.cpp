#include "demix/io/phases.hpp"

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"
#include "demix/core/json.hpp"

namespace demix {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFile = "phases.json";

/// Written in document order (ordered_json), read with any order.
nlohmann::ordered_json mark_json(const std::optional<PhaseMark>& m) {
  if (!m) return nullptr;
  return {{"time", m->time}, {"step", m->step}};
}

std::optional<PhaseMark> mark_of(const json& doc, const char* key, const fs::path& path) {
  const auto it = doc.find(key);
  if (it == doc.end() || it->is_null()) return std::nullopt;
  if (!it->is_object() || !it->contains("time") || !it->contains("step") || !(*it)["time"].is_number() ||
      !(*it)["step"].is_number_integer()) {
    throw InputError(
        fmt::format("{}: '{}' must be null or {{\"time\": seconds, \"step\": integer}}", path.string(), key));
  }
  return PhaseMark{(*it)["time"].get<double>(), (*it)["step"].get<std::int64_t>()};
}

}  // namespace

void write_phases(const std::string& dir, const RunPhases& p) {
  using ojson = nlohmann::ordered_json;
  ojson settled = mark_json(p.settled);
  if (p.settled) {
    settled["kinetic_energy_per_particle"] = number_or_null<ojson>(p.settle_kinetic_energy);
  }
  const ojson doc = {
      {"format", "demix-phases"},  {"version", 1},       {"scenario", p.scenario},           {"phase", p.phase},
      {"fill", mark_json(p.fill)}, {"settled", settled}, {"shear_start", mark_json(p.shear)}};
  write_file_atomically(fs::path(dir) / kFile, doc.dump(2) + '\n');
}

std::optional<RunPhases> read_phases(const std::string& dir) {
  const fs::path path = fs::path(dir) / kFile;
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path);
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON ({})", path.string(), e.what()));
  }
  if (!doc.is_object() || doc.value("format", "") != "demix-phases") {
    throw InputError(fmt::format("{}: not a demix phases file (\"format\": \"demix-phases\" missing)", path.string()));
  }
  RunPhases p;
  p.scenario = doc.value("scenario", "");
  p.phase = doc.value("phase", "");
  p.fill = mark_of(doc, "fill", path);
  p.settled = mark_of(doc, "settled", path);
  p.shear = mark_of(doc, "shear_start", path);
  p.settle_kinetic_energy = std::numeric_limits<double>::quiet_NaN();
  if (p.settled) {
    const json& k = doc["settled"]["kinetic_energy_per_particle"];
    if (k.is_number()) p.settle_kinetic_energy = k.get<double>();
  }
  return p;
}

}  // namespace demix
