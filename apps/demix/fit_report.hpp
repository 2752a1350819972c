#pragma once
// The commands' names for how a fit is reported (demix/fit/report.hpp).
#include "demix/fit/report.hpp"

namespace demix::app {
using demix::number_or_null;
using fit::warn_not_a_result;
}  // namespace demix::app
