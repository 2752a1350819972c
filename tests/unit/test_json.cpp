// JSON numbers (core/json.hpp): finite values stay numbers, exactly; NaN and ±inf become null.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "demix/core/json.hpp"

namespace {

TEST(JsonNumberOrNull, FiniteValuesStayNumbersExactly) {
  const nlohmann::json j = demix::number_or_null(0.1);
  ASSERT_TRUE(j.is_number_float());
  EXPECT_EQ(j.get<double>(), 0.1);
  EXPECT_EQ(demix::number_or_null(-0.0).dump(), "-0.0");
  EXPECT_EQ(demix::number_or_null(1e-300).get<double>(), 1e-300);
}

TEST(JsonNumberOrNull, NanAndInfinitiesAreNull) {
  for (const double v :
       {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_TRUE(demix::number_or_null(v).is_null()) << v;
    EXPECT_TRUE(demix::number_or_null<nlohmann::ordered_json>(v).is_null()) << v;
  }
  const nlohmann::ordered_json doc = {{"b", demix::number_or_null<nlohmann::ordered_json>(2.5)},
                                      {"a", demix::number_or_null<nlohmann::ordered_json>(std::nan(""))}};
  EXPECT_EQ(doc.dump(), R"({"b":2.5,"a":null})");
}

}  // namespace
