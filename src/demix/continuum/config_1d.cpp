#include "demix/continuum/config_1d.hpp"

#include <fmt/format.h>

#include "demix/continuum/fit.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

StressProfile ProfileArgs::make() const {
  if (!profile.empty() && !sigma_exp.empty())
    throw InputError("give either --sigma-k-exp A B or --profile FILE, not both");
  if (!profile.empty()) {
    // A space-time map of `analyze --window` (column t) gives its time averages.
    if (CsvTable::read(profile).has("t")) {
      MapColumns c;
      c.position = "bin_center";
      return profile_from_map(profile, c, rho_material);
    }
    return StressProfile::read_csv(profile, rho_material);
  }
  if (sigma_exp.size() != 2)
    throw InputError("the kinetic stress is required: --sigma-k-exp A B (Pa, 1/m) or --profile FILE");
  if (!(rho > 0.0)) throw InputError(fmt::format("--rho {}: the density must be > 0 (kg/m^3)", rho));
  return StressProfile::exponential(sigma_exp[0], sigma_exp[1], rho);
}

TimeScheme parse_scheme(const std::string& s) {
  if (s == "bdf2") return TimeScheme::bdf2;
  if (s == "euler") return TimeScheme::backward_euler;
  throw InputError(fmt::format("--scheme '{}' is unknown; allowed: bdf2, euler", s));
}

BootstrapOptions BootstrapArgs::options() const {
  if (bootstrap < 0)
    throw InputError(fmt::format("--bootstrap {}: the number of replicates must be >= 0 (0: off)", bootstrap));
  if (block_length < 0)
    throw InputError(fmt::format("--block-length {}: must be >= 0 frames (0: automatic)", block_length));
  if (bootstrap_seed < 0) throw InputError(fmt::format("--bootstrap-seed {}: must be >= 0", bootstrap_seed));
  return {bootstrap, block_length, static_cast<std::uint64_t>(bootstrap_seed),
          parse_bootstrap_scheme(bootstrap_scheme)};
}

void StartArgs::check() const {
  if (first_frame && phi0 >= 0.0)
    throw InputError("--phi0 and --start-from-first-frame exclude each other (the first frame is the start)");
}

void StartArgs::check_dt() const {
  if (dt < 0.0) throw InputError(fmt::format("--dt {}: must be > 0 (s)", dt));
}

void check_mobility(const std::string& mode, const std::string& option) {
  if (mode != "none" && mode != "shear")
    throw InputError(fmt::format("{} '{}' is unknown; allowed: none, shear", option, mode));
}

}  // namespace demix::continuum
