#include "demix/imaging/frames.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <system_error>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix::imaging {

namespace fs = std::filesystem;

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff";
}

std::vector<FrameRef> list_frames(const fs::path& dir, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("--fps must be a frame rate > 0 (frames per second), got " + std::to_string(fps));
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("frame folder '" + dir.string() + "' does not exist or is not a folder");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (e.is_regular_file() && is_image_file(e.path())) files.push_back(e.path());
  }
  if (ec) throw InputError("cannot read frame folder '" + dir.string() + "': " + ec.message());
  if (files.empty()) {
    throw InputError("frame folder '" + dir.string() +
                     "' holds no image; allowed frame files: .png, .jpg, .jpeg, .tif, .tiff");
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  std::vector<FrameRef> out;
  out.reserve(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) out.push_back({files[i], static_cast<double>(i) / fps});
  return out;
}

std::vector<FrameRef> read_frame_list(const fs::path& list_file) {
  std::ifstream in(list_file);
  if (!in) throw InputError("cannot open frame list '" + list_file.string() + "'");
  const fs::path base = list_file.parent_path();
  std::vector<FrameRef> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    std::string name;
    double t = 0.0;
    if (!(ls >> name >> t) || !std::isfinite(t)) {
      throw InputError("frame list '" + list_file.string() + "' line " + std::to_string(lineno) +
                       ": expected 'PATH TIME' (TIME in seconds), got '" + line + "'");
    }
    if (!out.empty() && !(t > out.back().time)) {
      throw InputError("frame list '" + list_file.string() + "' line " + std::to_string(lineno) +
                       ": times must increase, " + std::to_string(t) + " s follows " + std::to_string(out.back().time) +
                       " s");
    }
    fs::path p(name);
    if (p.is_relative()) p = base / p;
    out.push_back({p, t});
  }
  if (out.empty()) throw InputError("frame list '" + list_file.string() + "' names no frame");
  return out;
}

cv::Mat read_grey(const fs::path& p) {
  cv::Mat raw = cv::imread(p.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (raw.empty()) {
    throw InputError("cannot decode frame '" + p.string() +
                     "': not a readable PNG, JPEG or TIFF image (missing, truncated or corrupt)");
  }
  cv::Mat grey;
  if (raw.channels() == 3) {
    cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
  } else if (raw.channels() == 4) {
    cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
  } else if (raw.channels() == 1) {
    grey = raw;
  } else {
    throw InputError("frame '" + p.string() + "' has " + std::to_string(raw.channels()) +
                     " channels; allowed: 1 (grey), 3 (colour) or 4 (colour with alpha)");
  }
  double scale = 1.0;
  switch (grey.depth()) {
    case CV_8U:
      scale = 1.0 / 255.0;
      break;
    case CV_16U:
      scale = 1.0 / 65535.0;
      break;
    case CV_32F:
    case CV_64F:
      scale = 1.0;
      break;
    default:
      throw InputError("frame '" + p.string() +
                       "' has an unsupported pixel depth; allowed: 8 or 16 bit integer, float");
  }
  cv::Mat out;
  grey.convertTo(out, CV_32F, scale);
  return out;
}

void write_image_atomic(const fs::path& p, const cv::Mat& img) {
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(p.extension().string(), img, bytes);
  } catch (const cv::Exception& e) {
    throw InputError("cannot write image '" + p.string() + "': " + e.what());
  }
  if (!ok)
    throw InputError("cannot write image '" + p.string() + "': encoding as " + p.extension().string() + " failed");
  write_file_atomically(p, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace demix::imaging
