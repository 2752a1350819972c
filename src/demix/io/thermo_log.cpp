#include "demix/io/thermo_log.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix {

ThermoLog::ThermoLog(std::string path, const std::string& header) : path_(std::move(path)), text_(header + "\n") {
  publish();
}

ThermoLog ThermoLog::resume(std::string path, const std::string& header, std::int64_t rows) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: missing; cannot resume", path));
  ThermoLog log;
  log.path_ = std::move(path);
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw InputError(fmt::format("{}:1: the header is not the one this demix writes; cannot resume", log.path_));
  }
  log.text_ = line + "\n";
  while (log.rows_ < rows && std::getline(in, line)) {
    log.text_ += line + "\n";
    ++log.rows_;
  }
  if (log.rows_ < rows) {
    throw InputError(fmt::format("{}: holds {} rows, the checkpoint expects at least {}; cannot resume", log.path_,
                                 log.rows_, rows));
  }
  log.publish();  // later rows belong to steps after the checkpoint: they are written again
  return log;
}

void ThermoLog::add(const std::string& row) {
  text_ += row;
  text_ += '\n';
  ++rows_;
}

void ThermoLog::publish() const { write_file_atomically(path_, text_); }

}  // namespace demix
