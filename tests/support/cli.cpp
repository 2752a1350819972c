#include "cli.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace demix::test_support {

std::string shell_quote(const fs::path& p) {
  // Built by appending: GCC 12 warns falsely on "'" + s + "'".
  std::string s(1, '\'');
  s.append(p.string());
  s.push_back('\'');
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run_demix(const std::string& binary, const std::string& args, const fs::path& scratch, std::string& err) {
  const fs::path log = scratch / "stderr.txt";
  const int rc = std::system((shell_quote(binary) + " " + args + " 2> " + shell_quote(log)).c_str());
  err = slurp(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<double> csv_column(const fs::path& p, const std::string& name) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  const auto c = static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<double> v;
  while (c < head.size() && std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i <= c; ++i) std::getline(ss, cell, ',');
    v.push_back(std::stod(cell));
  }
  return v;
}

}  // namespace demix::test_support
