#include "demix/imaging/field_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>

#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::imaging {

namespace {

/// The sorted distinct values of a column (cell centres written with 10 digits are equal per row
/// or column of the grid).
std::vector<double> distinct(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

std::size_t index_of(const std::vector<double>& sorted, double x) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin());
}

}  // namespace

FieldMap draw_field_map(const std::filesystem::path& csv, const FieldMapOptions& o) {
  if (o.value.empty()) throw InputError("--value COLUMN is required: the scalar shown as grey");
  if (o.u.empty() != o.v.empty()) throw InputError("--u and --v go together (the vector's two components)");
  if (o.cell_px < 2 || o.cell_px > 1000) throw InputError(fmt::format("--cell-px {}: allowed 2 to 1000", o.cell_px));
  if (!(o.arrow_px_per_unit >= 0.0)) throw InputError("--arrow-scale must be >= 0 (0: automatic)");
  const CsvTable t = CsvTable::read(csv.string());
  const std::vector<double>&xs = t.column(o.x), &ys = t.column(o.y), &val = t.column(o.value);
  const std::vector<double>* u = o.u.empty() ? nullptr : &t.column(o.u);
  const std::vector<double>* v = o.v.empty() ? nullptr : &t.column(o.v);
  const std::vector<double> gx = distinct(xs), gy = distinct(ys);
  FieldMap m;
  m.nx = static_cast<int>(gx.size());
  m.ny = static_cast<int>(gy.size());
  if (t.rows() == 0 || gx.size() * gy.size() != t.rows()) {
    throw InputError(fmt::format("{}: {} rows are not a full grid of {} {} × {} {} cells", csv.string(), t.rows(),
                                 gx.size(), o.x, gy.size(), o.y));
  }
  double lo = o.value_lo, hi = o.value_hi;
  if (std::isnan(lo) || std::isnan(hi)) {
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (double q : val) {
      if (std::isfinite(q)) a = std::min(a, q), b = std::max(b, q);
    }
    if (std::isnan(lo)) lo = std::isfinite(a) ? a : 0.0;
    if (std::isnan(hi)) hi = std::isfinite(b) ? b : 1.0;
  }
  if (!(hi > lo)) hi = lo + 1.0;  // a uniform field: all mid-black
  m.value_lo = lo;
  m.value_hi = hi;
  const int c = o.cell_px;
  m.image = cv::Mat(m.ny * c, m.nx * c, CV_8UC3, cv::Scalar::all(128));
  double longest = 0.0;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    if (u && std::isfinite((*u)[k]) && std::isfinite((*v)[k]))
      longest = std::max(longest, std::hypot((*u)[k], (*v)[k]));
  }
  m.largest_vector = longest;
  if (u) m.arrow_px_per_unit = o.arrow_px_per_unit > 0 ? o.arrow_px_per_unit : (longest > 0 ? 0.9 * c / longest : 0.0);
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const int i = static_cast<int>(index_of(gx, xs[k]));
    const int j = m.ny - 1 - static_cast<int>(index_of(gy, ys[k]));  // y up
    const cv::Rect cell(i * c, j * c, c, c);
    if (std::isfinite(val[k])) {
      const double g = std::clamp((val[k] - lo) / (hi - lo), 0.0, 1.0);
      m.image(cell).setTo(cv::Scalar::all(std::round(g * 255.0)));
    }
  }
  if (u) {
    for (std::size_t k = 0; k < t.rows(); ++k) {
      if (!std::isfinite((*u)[k]) || !std::isfinite((*v)[k])) continue;
      const int i = static_cast<int>(index_of(gx, xs[k]));
      const int j = m.ny - 1 - static_cast<int>(index_of(gy, ys[k]));
      const cv::Point2d centre((i + 0.5) * c, (j + 0.5) * c);
      const cv::Point2d d((*u)[k] * m.arrow_px_per_unit, -(*v)[k] * m.arrow_px_per_unit);
      const cv::Point a(static_cast<int>(std::lround(centre.x - 0.5 * d.x)),
                        static_cast<int>(std::lround(centre.y - 0.5 * d.y)));
      const cv::Point b(static_cast<int>(std::lround(centre.x + 0.5 * d.x)),
                        static_cast<int>(std::lround(centre.y + 0.5 * d.y)));
      if (a != b) cv::arrowedLine(m.image, a, b, cv::Scalar(0, 0, 255), std::max(1, c / 16), cv::LINE_AA, 0, 0.3);
    }
  }
  return m;
}

}  // namespace demix::imaging
