#pragma once
// How the commands report a fit (docs/analysis.md, "Fits that are not a result"): a fit that is
// not a result (fit/verdict.hpp) keeps `"converged": false` and a `"reason"` in its JSON, null for
// its parameters and errors (NaN in CSV rows) and its optimiser's own numbers under `"raw"`, and
// prints one warning line on standard error; the command still exits 0 (a non-result is not an
// input error). A result has `"converged": true` and `"reason": ""`. Header-only: its users link
// nlohmann_json.
#include <iostream>
#include <string>

#include "demix/core/json.hpp"

namespace demix::fit {

using demix::number_or_null;  // core/json.hpp: a non-finite number is written as null

/// "demix: warning: <what>: not a result: <reason>" on standard error.
inline void warn_not_a_result(const std::string& what, const std::string& reason) {
  std::cerr << "demix: warning: " << what << ": not a result: " << reason << '\n';
}

}  // namespace demix::fit
