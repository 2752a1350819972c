#pragma once
// Names of enumerated options (on the command line and in run files) and their values, in one
// table per option: parse_name turns a name into its value, with an InputError that names the
// option, the value given and every allowed name; name_of is the reverse (for reports and the
// resolved run file).
//
//   constexpr std::array<NamedValue<Scheme>, 2> kSchemes{{{"blocks", Scheme::blocks}, {"cells", Scheme::cells}}};
//   parse_name(kSchemes, "--bootstrap-scheme", "moving");
//     -> InputError "--bootstrap-scheme 'moving' is unknown; allowed: blocks, cells"
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "demix/core/error.hpp"

namespace demix {

/// One allowed name of an option and the value it stands for.
template <class T>
struct NamedValue {
  std::string_view name;
  T value;
};

/// The allowed names in table order (for readers that check names themselves, e.g. TomlTable).
template <class T, std::size_t N>
std::vector<std::string> names_of(const std::array<NamedValue<T>, N>& table) {
  std::vector<std::string> out;
  for (const NamedValue<T>& e : table) out.emplace_back(e.name);
  return out;
}

/// The allowed names in table order, "a, b, c".
template <class T, std::size_t N>
std::string allowed_names(const std::array<NamedValue<T>, N>& table) {
  std::string s;
  for (const NamedValue<T>& e : table) {
    if (!s.empty()) s += ", ";
    s += e.name;
  }
  return s;
}

/// The value of `text` in `table`; InputError "<option> '<text>' is unknown; allowed: <names>" if
/// `text` is none of the names (compared exactly, case included).
template <class T, std::size_t N>
T parse_name(const std::array<NamedValue<T>, N>& table, std::string_view option, std::string_view text) {
  for (const NamedValue<T>& e : table) {
    if (e.name == text) return e.value;
  }
  throw InputError(std::string(option) + " '" + std::string(text) + "' is unknown; allowed: " + allowed_names(table));
}

/// The name of `value`: the first entry of `table` with that value. A value without a name is a
/// programming error (std::logic_error).
template <class T, std::size_t N>
std::string_view name_of(const std::array<NamedValue<T>, N>& table, T value) {
  for (const NamedValue<T>& e : table) {
    if (e.value == value) return e.name;
  }
  throw std::logic_error("name_of: a value without a name in its table");
}

}  // namespace demix
