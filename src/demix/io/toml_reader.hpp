#pragma once
// Strict reading of TOML tables: every key must be known, of the right type and in range;
// errors read "FILE:LINE: what is wrong; allowed: …" and are thrown as InputError.
#include <toml++/toml.h>
#include <string>
#include <vector>

namespace demix {

class TomlTable {
 public:
  TomlTable(const toml::table& t, std::string file, std::string path)
      : t_(t), file_(std::move(file)), path_(std::move(path)) {}

  bool has(const std::string& key) const { return t_.contains(key); }
  double number(const std::string& key, double fallback, double lo, double hi, const char* unit);
  double required_number(const std::string& key, double lo, double hi, const char* unit);
  long integer(const std::string& key, long fallback, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback, double lo, double hi);
  std::vector<std::string> strings(const std::string& key, std::vector<std::string> fallback);
  /// A sub-table (optional: an empty one if absent).
  TomlTable table(const std::string& key);
  /// Throws for the first key that no accessor asked for: "FILE:LINE: unknown key 'k'; allowed: …"
  /// with the keys the accessors asked for.
  void reject_unknown() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string where(const toml::node* n) const;

 private:
  const toml::node* get(const std::string& key);
  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const toml::table& t_;
  std::string file_, path_;
  std::vector<std::string> used_;
  static const toml::table& empty();
};

/// Parses a TOML file; syntax errors become InputError with file:line:column, and a file that
/// cannot be read "cannot open configuration file 'FILE': REASON".
toml::table parse_toml_file(const std::string& path);
/// Parses TOML text; errors name `name` (e.g. "<dict>" or a file it came from) with line and column.
toml::table parse_toml_text(const std::string& text, const std::string& name);

}  // namespace demix
