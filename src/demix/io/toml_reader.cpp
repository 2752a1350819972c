#include "demix/io/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "demix/core/error.hpp"

namespace demix {

toml::table parse_toml_file(const std::string& path) {
  // toml++ says only "File could not be opened for reading" at line 0, column 0: name the file
  // and the reason instead.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(fmt::format("cannot open configuration file '{}': it is a directory", path));
  }
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw InputError(fmt::format("cannot open configuration file '{}': {}", path, std::strerror(errno)));
  }
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: {}", path, b.line, b.column, e.description()));
  }
}

toml::table parse_toml_text(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: {}", name, b.line, b.column, e.description()));
  }
}

namespace {
const char* type_name(const toml::node& n) {
  if (n.is_string()) return "a string";
  if (n.is_integer()) return "an integer";
  if (n.is_floating_point()) return "a float";
  if (n.is_boolean()) return "a boolean";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date/time";
}
}  // namespace

const toml::table& TomlTable::empty() {
  static const toml::table t;
  return t;
}

std::string TomlTable::where(const toml::node* n) const {
  if (n && n->source().begin.line > 0) return fmt::format("{}:{}", file_, n->source().begin.line);
  return fmt::format("{}:{}", file_, t_.source().begin.line > 0 ? t_.source().begin.line : 1);
}

void TomlTable::fail(const std::string& key, const std::string& what) const {
  throw InputError(fmt::format("{}: {}: {}", where(t_.get(key)), name(key), what));
}

const toml::node* TomlTable::get(const std::string& key) {
  used_.push_back(key);
  return t_.get(key);
}

double TomlTable::number(const std::string& key, double fallback, double lo, double hi, const char* unit) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  double v;
  if (auto f = n->as_floating_point()) {
    v = f->get();
  } else if (auto i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    fail(key, fmt::format("expected a number ({}), got {}", unit, type_name(*n)));
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    fail(key, fmt::format("value {} is out of range; allowed: {} <= value <= {} ({})", v, lo, hi, unit));
  }
  return v;
}

double TomlTable::required_number(const std::string& key, double lo, double hi, const char* unit) {
  if (!t_.contains(key)) {
    throw InputError(fmt::format("{}: {}: missing required value; allowed: {} <= value <= {} ({})", where(nullptr),
                                 name(key), lo, hi, unit));
  }
  return number(key, 0.0, lo, hi, unit);
}

long TomlTable::integer(const std::string& key, long fallback, long lo, long hi) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto i = n->as_integer();
  if (!i) fail(key, "expected an integer");
  const long v = static_cast<long>(i->get());
  if (v < lo || v > hi) fail(key, fmt::format("value {} is out of range; allowed: {} <= value <= {}", v, lo, hi));
  return v;
}

bool TomlTable::boolean(const std::string& key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto b = n->as_boolean();
  if (!b) fail(key, "expected true or false");
  return b->get();
}

std::string TomlTable::string(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto s = n->as_string();
  if (!s) fail(key, fmt::format("expected a string; allowed: {}", fmt::join(allowed, ", ")));
  const std::string v = s->get();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    fail(key, fmt::format("'{}' is not known; allowed: {}", v, fmt::join(allowed, ", ")));
  }
  return v;
}

std::vector<double> TomlTable::numbers(const std::string& key, std::vector<double> fallback, double lo, double hi) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto a = n->as_array();
  if (!a) fail(key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    double v;
    if (auto f = e.as_floating_point()) {
      v = f->get();
    } else if (auto i = e.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(key, "expected an array of numbers");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail(key, fmt::format("element {} is out of range; allowed: {} <= value <= {}", v, lo, hi));
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> TomlTable::strings(const std::string& key, std::vector<std::string> fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto a = n->as_array();
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    auto s = e.as_string();
    if (!s) fail(key, "expected an array of strings");
    out.push_back(s->get());
  }
  return out;
}

TomlTable TomlTable::table(const std::string& key) {
  const toml::node* n = get(key);
  if (!n) return TomlTable(empty(), file_, name(key));
  auto t = n->as_table();
  if (!t) fail(key, "expected a table");
  return TomlTable(*t, file_, name(key));
}

void TomlTable::reject_unknown() const {
  for (auto&& [k, v] : t_) {
    const std::string key(k.str());
    if (std::find(used_.begin(), used_.end(), key) == used_.end()) {
      // The allowed keys are those the accessors asked for, in the order they asked.
      std::vector<std::string> allowed;
      for (const std::string& u : used_)
        if (std::find(allowed.begin(), allowed.end(), u) == allowed.end()) allowed.push_back(u);
      throw InputError(
          fmt::format("{}: unknown key '{}'; allowed: {}", where(&v), name(key), fmt::join(allowed, ", ")));
    }
  }
}

}  // namespace demix
