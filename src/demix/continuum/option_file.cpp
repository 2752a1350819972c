#include "demix/continuum/option_file.hpp"

#include <fmt/format.h>

#include <climits>
#include <filesystem>
#include <limits>

#include "demix/io/toml_reader.hpp"

namespace demix::continuum {

namespace {
constexpr double kBig = std::numeric_limits<double>::max();

/// The line of `n` in its file (1 when unknown).
int line_of(const toml::node& n) { return n.source().begin.line > 0 ? static_cast<int>(n.source().begin.line) : 1; }
}  // namespace

toml::table read_config_file(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) throw InputError(fmt::format("--config '{}': no such file", file));
  return parse_toml_file(file);
}

void reject_unknown_keys(TomlTable& t, const std::vector<std::string>& allowed) {
  // TomlTable knows the keys its accessors asked for; it has no way to declare a key without
  // reading it, so ask for each as a string and drop the type error: the key is known either way
  // and its value is checked when it is read.
  for (const std::string& key : allowed) {
    try {
      (void)t.string(key, "", {});
    } catch (const InputError&) {
    }
  }
  t.reject_unknown();
}

void read_key(TomlTable& t, const std::string& key, double& v, const std::string& unit,
              const std::vector<std::string>& /*allowed*/) {
  v = t.number(key, v, -kBig, kBig, unit.c_str());
}

void read_key(TomlTable& t, const std::string& key, int& v, const std::string& /*unit*/,
              const std::vector<std::string>& /*allowed*/) {
  v = static_cast<int>(t.integer(key, v, INT_MIN, INT_MAX));
}

void read_key(TomlTable& t, const std::string& key, bool& v, const std::string& /*unit*/,
              const std::vector<std::string>& /*allowed*/) {
  v = t.boolean(key, v);
}

void read_key(TomlTable& t, const std::string& key, std::string& v, const std::string& /*unit*/,
              const std::vector<std::string>& allowed) {
  v = t.string(key, v, allowed);
}

void read_key(TomlTable& t, const std::string& key, std::vector<double>& v, const std::string& unit,
              const std::vector<std::string>& /*allowed*/) {
  v = t.numbers(key, v, -kBig, kBig);
  if (v.size() != 2) t.fail(key, fmt::format("expected an array of two numbers [A, B] ({})", unit));
}

void OptionFile::apply(const std::string& file) {
  if (file.empty()) return;
  file_ = file;
  const toml::table t = read_config_file(file);
  TomlTable tt(t, file, "");
  std::vector<std::string> keys;
  for (const Entry& e : entries_) keys.push_back(e.key);
  reject_unknown_keys(tt, keys);
  for (const Entry& e : entries_) {
    const toml::node* n = t.get(e.key);
    if (n == nullptr) continue;
    const bool from_file = !e.on_command_line();
    e.read(tt, e.key, from_file);
    if (from_file) line_[e.name] = line_of(*n);
  }
}

bool OptionFile::given(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.on_command_line() || line_.count(name) != 0;
  return false;
}

void OptionFile::require(const std::string& name, const std::string& what) const {
  if (!given(name))
    throw InputError(
        fmt::format("{} is required ({}); or give the key '{}' in the --config file", name, what, key_of(name)));
}

void OptionFile::rethrow_with_file_line(const InputError& e) const {
  const std::string what = e.what();
  for (const auto& [name, line] : line_)
    if (what.rfind(name + " ", 0) == 0 || what.rfind(name + ":", 0) == 0)
      throw InputError(fmt::format("{}:{}: {} (key '{}')", file_, line, what, key_of(name)));
  throw;
}

std::string OptionFile::key_of(const std::string& name) {
  std::string k = name.substr(name.find_first_not_of('-'));
  for (char& c : k)
    if (c == '-') c = '_';
  return k;
}

}  // namespace demix::continuum
