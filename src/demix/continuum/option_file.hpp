#pragma once
// The options of a `demix continuum` subcommand that may also be given as keys of a TOML file
// (`--config FILE.toml`): the key is the long option name without its dashes, inner dashes as
// underscores (--t-end → t_end). A value given on the command line overrides the file's; the
// file's values are type-checked all the same, and its keys are strict (TomlTable::reject_unknown).
#include <toml++/toml.h>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "demix/core/error.hpp"

namespace demix {
class TomlTable;
}

namespace demix::continuum {

/// Parses the configuration file `file` (a missing one: "--config 'FILE': no such file").
toml::table read_config_file(const std::string& file);

/// Makes the keys `allowed` known to `t`, whatever their values, then throws for the first other
/// key: "FILE:LINE: unknown key 'k'; allowed: …" in the order of `allowed`. The values are read
/// (and checked) afterwards.
void reject_unknown_keys(TomlTable& t, const std::vector<std::string>& allowed);

/// The values of one TOML key, type- and range-checked as TomlTable reads them (`unit` names the
/// unit in messages; `allowed`, when not empty, the strings accepted).
void read_key(TomlTable& t, const std::string& key, double& v, const std::string& unit,
              const std::vector<std::string>& allowed);
void read_key(TomlTable& t, const std::string& key, int& v, const std::string& unit,
              const std::vector<std::string>& allowed);
void read_key(TomlTable& t, const std::string& key, bool& v, const std::string& unit,
              const std::vector<std::string>& allowed);
void read_key(TomlTable& t, const std::string& key, std::string& v, const std::string& unit,
              const std::vector<std::string>& allowed);
/// An array of two numbers [A, B].
void read_key(TomlTable& t, const std::string& key, std::vector<double>& v, const std::string& unit,
              const std::vector<std::string>& allowed);

/// The options of one subcommand bound to their variables, with whether the command line gave
/// each (a callback, so that this does not depend on the command-line parser).
class OptionFile {
 public:
  using GivenOnCommandLine = std::function<bool()>;

  /// Binds option `name` ("--width") to `var`.
  template <typename T>
  void bind(const std::string& name, T& var, GivenOnCommandLine on_command_line, std::string unit = "",
            std::vector<std::string> allowed = {}) {
    entries_.push_back({key_of(name), name, std::move(on_command_line),
                        [&var, unit = std::move(unit), allowed = std::move(allowed)](
                            TomlTable& t, const std::string& key, bool assign) {
                          T v = var;
                          read_key(t, key, v, unit, allowed);
                          if (assign) var = v;
                        }});
  }

  /// Reads `file` (when not empty) and sets every option that the command line did not give.
  void apply(const std::string& file);

  /// Whether option `name` (e.g. "--width") was given, on the command line or in the file.
  [[nodiscard]] bool given(const std::string& name) const;
  /// Throws unless `name` was given: "--width is required (WHAT); or give the key 'width' …".
  void require(const std::string& name, const std::string& what) const;

  /// Runs `f`; an InputError about an option whose value came from the file ("--width -1: …")
  /// is rethrown as "FILE:LINE: --width -1: … (key 'width')".
  template <typename F>
  auto run(F&& f) const {
    try {
      return f();
    } catch (const InputError& e) {
      rethrow_with_file_line(e);
    }
  }

  /// The key of option `name`: "--t-end" → "t_end".
  static std::string key_of(const std::string& name);

 private:
  struct Entry {
    std::string key, name;
    GivenOnCommandLine on_command_line;
    std::function<void(TomlTable&, const std::string&, bool)> read;
  };
  /// Rethrows `e` (being handled) with the file and line of the option it names, if from the file.
  [[noreturn]] void rethrow_with_file_line(const InputError& e) const;

  std::vector<Entry> entries_;
  std::map<std::string, int> line_;  // option name → line in the file, for the values taken from it
  std::string file_;
};

}  // namespace demix::continuum
