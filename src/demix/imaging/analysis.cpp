#include "demix/imaging/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "demix/core/error.hpp"

namespace demix::imaging {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  const double lo = *std::max_element(v.begin(), mid);
  return 0.5 * (lo + hi);
}

cv::Mat read_checked(const FrameRef& f, int w, int h, const FrameRef& first) {
  cv::Mat img = read_grey(f.path);
  if (img.cols != w || img.rows != h) {
    throw InputError("frame '" + f.path.string() + "' is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                     " px but the first frame '" + first.path.string() + "' is " + std::to_string(w) + "x" +
                     std::to_string(h) + " px; all frames must have the same size");
  }
  return img;
}

// Pixel-wise median of a few images (the reference: robust to a bad frame among them).
cv::Mat median_image(const std::vector<cv::Mat>& imgs) {
  cv::Mat out(imgs[0].size(), CV_32F);
  std::vector<float> v(imgs.size());
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      for (std::size_t k = 0; k < imgs.size(); ++k) v[k] = imgs[k].at<float>(y, x);
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      out.at<float>(y, x) = v[v.size() / 2];
    }
  }
  return out;
}

// Smooth background inside the container: normalised convolution blur(img·mask) / blur(mask), so
// that the dark outside of the rim does not leak in. Outside the mask the value is 1.
cv::Mat masked_background(const cv::Mat& img, const cv::Mat& mask, double sigma_px) {
  cv::Mat num_img, den;
  cv::GaussianBlur(img.mul(mask), num_img, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_CONSTANT);
  cv::GaussianBlur(mask, den, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_CONSTANT);
  cv::Mat out(img.size(), CV_32F);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const float d = den.at<float>(y, x);
      const float v = d > 1e-3f ? num_img.at<float>(y, x) / d : 1.0f;
      out.at<float>(y, x) = v > 1e-6f ? v : 1e-6f;
    }
  }
  return out;
}

constexpr int kSectors = 16;  // angular sectors for the bad-frame test

struct Bins {
  std::vector<int> index;   // per pixel: bin or -1
  std::vector<int> sector;  // per pixel: angular sector (annulus pixels only)
  std::vector<int> sector_count;
  std::vector<double> radius_mm;
  std::vector<int> count;
};

}  // namespace

int AnalysisResult::frames_used() const { return static_cast<int>(std::count(used.begin(), used.end(), true)); }

double purged_width(const std::vector<double>& radius, const std::vector<double>& profile, double cutoff, int sign,
                    double& center, bool& clipped) {
  center = kNaN;
  clipped = false;
  const std::size_t n = profile.size();
  if (n == 0) return 0.0;
  std::size_t ext = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (sign * profile[i] > sign * profile[ext]) ext = i;
  }
  auto pass = [&](std::size_t i) { return sign * (profile[i] - cutoff) > 0; };
  if (!pass(ext)) return 0.0;
  std::size_t a = ext, b = ext;
  while (a > 0 && pass(a - 1)) --a;
  while (b + 1 < n && pass(b + 1)) ++b;
  auto cross = [&](std::size_t out_bin, std::size_t in_bin) {
    const double p0 = profile[out_bin], p1 = profile[in_bin];
    const double f = p1 != p0 ? (cutoff - p0) / (p1 - p0) : 0.5;
    return radius[out_bin] + std::clamp(f, 0.0, 1.0) * (radius[in_bin] - radius[out_bin]);
  };
  double left = radius[a], right = radius[b];
  if (a == 0) {
    clipped = true;
  } else {
    left = cross(a - 1, a);
  }
  if (b + 1 == n) {
    clipped = true;
  } else {
    right = cross(b + 1, b);
  }
  center = 0.5 * (left + right);
  return right - left;
}

AnalysisResult analyze_sequence(const std::vector<FrameRef>& frames, const AnalysisOptions& opt) {
  if (frames.empty()) throw InputError("the frame sequence is empty");
  if (!(opt.r_outer_mm > 0))
    throw InputError("--r-outer (container radius R_o, mm) must be > 0, got " + num(opt.r_outer_mm));
  if (!(opt.r_in_mm >= 0) || !(opt.r_out_mm > opt.r_in_mm)) {
    throw InputError("the annulus must satisfy 0 <= --r-in < --r-out (mm), got r_in = " + num(opt.r_in_mm) +
                     ", r_out = " + num(opt.r_out_mm));
  }
  if (opt.r_out_mm > opt.r_outer_mm) {
    throw InputError("--r-out = " + num(opt.r_out_mm) + " mm lies outside the container (--r-outer = " +
                     num(opt.r_outer_mm) + " mm); allowed: r_out <= r_outer");
  }
  if (opt.px_per_mm && !(*opt.px_per_mm > 0)) throw InputError("--px-per-mm must be > 0, got " + num(*opt.px_per_mm));
  if (!(opt.cutoff_fraction > 0 && opt.cutoff_fraction < 1)) {
    throw InputError("the cutoff fraction must lie in (0, 1), got " + num(opt.cutoff_fraction));
  }
  if (!(opt.background_sigma_mm > 0))
    throw InputError("the background blur must be > 0 mm, got " + num(opt.background_sigma_mm));

  AnalysisResult res;
  res.frames = frames;
  const std::size_t nf = frames.size();
  cv::Mat first = read_grey(frames[0].path);
  const int w = first.cols, h = first.rows;
  res.width_px = w;
  res.height_px = h;

  // Reference: the median of the first frames (also the image the rim is found in).
  const std::size_t nref = std::min<std::size_t>(nf, static_cast<std::size_t>(std::max(1, opt.reference_frames)));
  std::vector<cv::Mat> ref_imgs{first};
  for (std::size_t i = 1; i < nref; ++i) ref_imgs.push_back(read_checked(frames[i], w, h, frames[0]));
  const cv::Mat reference = ref_imgs.size() > 2 ? median_image(ref_imgs) : ref_imgs[0];

  CalibrationResult& cal = res.calibration;
  if (opt.center_x && opt.center_y && opt.px_per_mm) {
    cal.cx = *opt.center_x;
    cal.cy = *opt.center_y;
    cal.px_per_mm = *opt.px_per_mm;
  } else {
    const RimDetection rim = detect_rim(reference);
    cal.rim = rim;
    cal.from_rim = true;
    cal.cx = opt.center_x ? *opt.center_x : rim.circle.cx;
    cal.cy = opt.center_y ? *opt.center_y : rim.circle.cy;
    cal.px_per_mm = opt.px_per_mm ? *opt.px_per_mm : rim.circle.r / opt.r_outer_mm;
  }
  const double s = cal.px_per_mm;
  const double rin_px = opt.r_in_mm * s, rout_px = opt.r_out_mm * s, ro_px = opt.r_outer_mm * s;
  if (cal.cx - rout_px < -0.5 || cal.cx + rout_px > w - 0.5 || cal.cy - rout_px < -0.5 || cal.cy + rout_px > h - 0.5) {
    throw InputError("the annulus (r_out = " + num(opt.r_out_mm) + " mm = " + num(rout_px) + " px around the centre (" +
                     num(cal.cx) + ", " + num(cal.cy) + ") px) extends beyond the " + std::to_string(w) + "x" +
                     std::to_string(h) + " px image; allowed: the whole annulus inside the image");
  }

  // Radial bins over the annulus, by pixel-centre radius.
  const double bin_px = opt.bin_mm > 0 ? opt.bin_mm * s : 0.5;
  const int nb = std::max(1, static_cast<int>(std::ceil((rout_px - rin_px) / bin_px - 1e-9)));
  if (nb < 3) throw InputError("the annulus spans fewer than 3 radial bins; widen --r-in/--r-out or use smaller bins");
  Bins bins;
  bins.index.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  bins.radius_mm.assign(static_cast<std::size_t>(nb), 0.0);
  bins.count.assign(static_cast<std::size_t>(nb), 0);
  bins.sector.assign(bins.index.size(), 0);
  bins.sector_count.assign(kSectors, 0);
  cv::Mat mask(h, w, CV_32F, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x - cal.cx, y - cal.cy);
      if (r < ro_px - 1.0) mask.at<float>(y, x) = 1.0f;
      if (r < rin_px || r >= rout_px) continue;
      const int b = std::min(nb - 1, static_cast<int>((r - rin_px) / bin_px));
      const std::size_t pix = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      bins.index[pix] = b;
      const double th = std::atan2(y - cal.cy, x - cal.cx) + std::numbers::pi;
      const int sec = std::min(kSectors - 1, static_cast<int>(th / (2 * std::numbers::pi) * kSectors));
      bins.sector[pix] = sec;
      ++bins.sector_count[static_cast<std::size_t>(sec)];
      bins.radius_mm[static_cast<std::size_t>(b)] += r / s;
      ++bins.count[static_cast<std::size_t>(b)];
    }
  }
  for (int b = 0; b < nb; ++b) {
    if (bins.count[static_cast<std::size_t>(b)] == 0) {
      throw InputError("radial bin " + std::to_string(b) + " of the annulus holds no pixel; use larger bins (--bin)");
    }
    bins.radius_mm[static_cast<std::size_t>(b)] /= bins.count[static_cast<std::size_t>(b)];
  }
  res.radius_mm = bins.radius_mm;

  const double sigma_px = opt.background_sigma_mm * s;
  cv::Mat ref_bg;
  if (opt.background == Background::reference) ref_bg = masked_background(reference, mask, sigma_px);

  // Profiles: θ-averaged normalised grey level per bin, every frame.
  res.profiles.assign(nf, std::vector<double>(static_cast<std::size_t>(nb), 0.0));
  std::vector<std::vector<double>> sector_mean(nf, std::vector<double>(kSectors, 0.0));
  for (std::size_t i = 0; i < nf; ++i) {
    cv::Mat img = i < ref_imgs.size() ? ref_imgs[i] : read_checked(frames[i], w, h, frames[0]);
    cv::Mat norm;
    if (opt.background == Background::reference) {
      cv::divide(img, ref_bg, norm);
    } else if (opt.background == Background::self) {
      cv::divide(img, masked_background(img, mask, sigma_px), norm);
    } else {
      norm = img;
    }
    std::vector<double>& p = res.profiles[i];
    std::vector<double>& sm = sector_mean[i];
    for (int y = 0; y < h; ++y) {
      const float* row = norm.ptr<float>(y);
      const std::size_t off = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      for (int x = 0; x < w; ++x) {
        const int b = bins.index[off + static_cast<std::size_t>(x)];
        if (b < 0) continue;
        p[static_cast<std::size_t>(b)] += row[x];
        sm[static_cast<std::size_t>(bins.sector[off + static_cast<std::size_t>(x)])] += row[x];
      }
    }
    for (int b = 0; b < nb; ++b) p[static_cast<std::size_t>(b)] /= bins.count[static_cast<std::size_t>(b)];
    for (int k = 0; k < kSectors; ++k)
      sm[static_cast<std::size_t>(k)] /= std::max(1, bins.sector_count[static_cast<std::size_t>(k)]);
  }

  // Bad frames (glare, exposure jumps, an object over the cell): compared with the median of its
  // four nearest frames, a frame's radial profile (RMS over bins) or one of its 16 angular sectors
  // (mean over the annulus) departs by more than max(factor × the typical departure, floor).
  res.used.assign(nf, true);
  if (nf >= 5) {
    std::vector<double> dev_profile(nf, 0.0), dev_sector(nf, 0.0);
    for (std::size_t i = 0; i < nf; ++i) {
      std::vector<std::size_t> near;
      for (std::size_t d = 1; near.size() < 4 && d < nf; ++d) {
        if (i >= d) near.push_back(i - d);
        if (i + d < nf && near.size() < 4) near.push_back(i + d);
      }
      std::vector<double> v(near.size());
      double ss = 0;
      for (int b = 0; b < nb; ++b) {
        for (std::size_t k = 0; k < near.size(); ++k) v[k] = res.profiles[near[k]][static_cast<std::size_t>(b)];
        const double d = res.profiles[i][static_cast<std::size_t>(b)] - median_of(v);
        ss += d * d;
      }
      dev_profile[i] = std::sqrt(ss / nb);
      for (int q = 0; q < kSectors; ++q) {
        for (std::size_t k = 0; k < near.size(); ++k) v[k] = sector_mean[near[k]][static_cast<std::size_t>(q)];
        dev_sector[i] = std::max(dev_sector[i], std::abs(sector_mean[i][static_cast<std::size_t>(q)] - median_of(v)));
      }
    }
    const double lim_p = std::max(opt.bad_frame_factor * median_of(dev_profile), opt.bad_frame_floor);
    const double lim_s = std::max(opt.bad_frame_factor * median_of(dev_sector), opt.bad_frame_floor);
    for (std::size_t i = 0; i < nf; ++i) {
      if (dev_profile[i] > lim_p || dev_sector[i] > lim_s) {
        res.used[i] = false;
        res.skipped.push_back(frames[i].path.filename().string() + ": departs from its neighbours by " +
                              num(dev_profile[i]) + " (profile RMS, limit " + num(lim_p) + ") and " +
                              num(dev_sector[i]) + " (worst angular sector, limit " + num(lim_s) +
                              "), in normalised grey levels");
      }
    }
  }
  std::vector<std::size_t> good;
  for (std::size_t i = 0; i < nf; ++i) {
    if (res.used[i]) good.push_back(i);
  }
  if (good.empty()) throw InputError("every frame was rejected as bad; nothing to analyse");

  // Baseline (mixed state) from the first good frames; purged level from the last quarter.
  std::vector<double> early;
  for (std::size_t k = 0; k < std::min<std::size_t>(3, good.size()); ++k) {
    for (double v : res.profiles[good[k]]) early.push_back(v);
  }
  res.baseline = median_of(early);
  const std::size_t nlate = std::max<std::size_t>(1, good.size() / 4);
  std::vector<double> late(static_cast<std::size_t>(nb), 0.0);
  for (std::size_t k = good.size() - nlate; k < good.size(); ++k) {
    for (int b = 0; b < nb; ++b)
      late[static_cast<std::size_t>(b)] +=
          res.profiles[good[k]][static_cast<std::size_t>(b)] / static_cast<double>(nlate);
  }
  std::vector<double> late_s(late.size());
  for (std::size_t b = 0; b < late.size(); ++b) {
    const std::size_t lo = b > 0 ? b - 1 : b, hi = std::min(late.size() - 1, b + 1);
    double sum = 0;
    for (std::size_t k = lo; k <= hi; ++k) sum += late[k];
    late_s[b] = sum / static_cast<double>(hi - lo + 1);
  }
  const auto [mn, mx] = std::minmax_element(late_s.begin(), late_s.end());
  res.purged_sign =
      opt.purged_sign != 0 ? (opt.purged_sign > 0 ? 1 : -1) : (*mx - res.baseline >= res.baseline - *mn ? 1 : -1);
  res.purged_level = res.purged_sign > 0 ? *mx : *mn;
  res.cutoff =
      opt.cutoff_level ? *opt.cutoff_level : res.baseline + opt.cutoff_fraction * (res.purged_level - res.baseline);

  // Widths and zone centres.
  res.width_mm.assign(nf, kNaN);
  res.zone_center_mm.assign(nf, kNaN);
  res.zone_clipped.assign(nf, false);
  std::vector<double> t, y;
  double wsum = 0, csum = 0;
  for (std::size_t i : good) {
    double c = kNaN;
    bool clipped = false;
    const double dr = purged_width(res.radius_mm, res.profiles[i], res.cutoff, res.purged_sign, c, clipped);
    res.width_mm[i] = dr;
    res.zone_center_mm[i] = c;
    res.zone_clipped[i] = clipped;
    t.push_back(frames[i].time);
    y.push_back(dr / opt.r_outer_mm);
    if (dr > 0 && !clipped) {
      wsum += dr;
      csum += dr * c;
    }
  }
  if (wsum > 0) {
    res.band_center_mm = csum / wsum;
  } else {
    const auto ext = res.purged_sign > 0 ? mx : mn;
    res.band_center_mm = res.radius_mm[static_cast<std::size_t>(ext - late_s.begin())];
  }
  res.fit = fit_purging(t, y);
  return res;
}

}  // namespace demix::imaging
