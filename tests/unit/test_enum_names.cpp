// Name <-> value tables of enumerated options (core/enum_names.hpp).
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "demix/core/enum_names.hpp"
#include "demix/core/error.hpp"

namespace {

enum class Colour { red, green, blue };
constexpr std::array<demix::NamedValue<Colour>, 4> kColours{
    {{"red", Colour::red}, {"green", Colour::green}, {"blue", Colour::blue}, {"rgb-blue", Colour::blue}}};

TEST(EnumNames, ParsesEveryNameAndNamesEveryValue) {
  for (const auto& e : kColours) EXPECT_EQ(demix::parse_name(kColours, "--colour", e.name), e.value);
  EXPECT_EQ(demix::name_of(kColours, Colour::red), "red");
  EXPECT_EQ(demix::name_of(kColours, Colour::blue), "blue") << "the first name of a value is its name";
  for (const Colour c : {Colour::red, Colour::green, Colour::blue}) {
    EXPECT_EQ(demix::parse_name(kColours, "--colour", demix::name_of(kColours, c)), c);
  }
}

TEST(EnumNames, AnUnknownNameIsAnInputErrorNamingTheOptionTheValueAndTheAllowedNames) {
  try {
    (void)demix::parse_name(kColours, "--colour", "Red");
    FAIL() << "names are compared exactly";
  } catch (const demix::InputError& e) {
    EXPECT_STREQ(e.what(), "--colour 'Red' is unknown; allowed: red, green, blue, rgb-blue");
  }
  EXPECT_THROW((void)demix::parse_name(kColours, "--colour", ""), demix::InputError);
  EXPECT_EQ(demix::allowed_names(kColours), "red, green, blue, rgb-blue");
  EXPECT_EQ(demix::names_of(kColours), (std::vector<std::string>{"red", "green", "blue", "rgb-blue"}));
}

TEST(EnumNames, WorksForPlainValuesAndRefusesAValueWithoutName) {
  constexpr std::array<demix::NamedValue<int>, 3> kSigns{{{"auto", 0}, {"bright", 1}, {"dark", -1}}};
  EXPECT_EQ(demix::parse_name(kSigns, "--purged", "dark"), -1);
  EXPECT_EQ(demix::name_of(kSigns, 1), "bright");
  EXPECT_THROW((void)demix::name_of(kSigns, 7), std::logic_error);
}

}  // namespace
