#pragma once
// JSON numbers in the reports of demix (fits, phases, pair parameters): a number that is not a
// result (NaN, ±inf) is written as null, explicitly (nlohmann::json writes NaN as null too, but
// would keep it a number in memory, and readers of our JSON test for null).
#include <cmath>
#include <nlohmann/json.hpp>

namespace demix {

/// `v` as a JSON number, or null if it is not finite. `Json` is nlohmann::json or
/// nlohmann::ordered_json (the document the value goes into).
template <class Json = nlohmann::json>
Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace demix
