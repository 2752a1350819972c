#pragma once
// Running the `demix` binary from the tests, and reading back what it wrote.
#include <filesystem>
#include <string>
#include <vector>

namespace demix::test_support {

/// `p` single-quoted for the shell.
std::string shell_quote(const std::filesystem::path& p);

/// The whole of the file `p` ("" if it cannot be read).
std::string slurp(const std::filesystem::path& p);

/// Runs `'binary' args` through the shell with its standard error written to
/// `scratch`/stderr.txt (standard output is left alone); `err` gets what it wrote there.
/// Returns the exit code, or -1 if it did not exit normally.
int run_demix(const std::string& binary, const std::string& args, const std::filesystem::path& scratch,
              std::string& err);

/// Column `name` of a CSV file (header line, then numbers) as numbers; empty if no such column.
std::vector<double> csv_column(const std::filesystem::path& p, const std::string& name);

}  // namespace demix::test_support
