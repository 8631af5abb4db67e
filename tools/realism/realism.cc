// Realism statistics: one pass over the frames for the per-frame statistics, pairs for the
// temporal ones; then the comparison of two sets. The report: realism_report.cc.
#include "tools/realism/realism.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "slam/util/error.h"

namespace abslam::realism {
namespace fs = std::filesystem;
namespace {

constexpr int kNoiseBins = 16;      // of 16 grey levels
constexpr int kFalloffBins = 10;    // of 0.1 normalised radius
constexpr int kGradientMax = 1024;  // histogram of unit bins up to here

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

// Percentile of a histogram of unit bins (value = bin index + 0.5).
double HistPercentile(const std::vector<double>& counts, double q) {
  double total = 0.0;
  for (double c : counts) total += c;
  double acc = 0.0;
  for (size_t i = 0; i < counts.size(); ++i) {
    acc += counts[i];
    if (acc >= q * total) return double(i) + 0.5;
  }
  return double(counts.size());
}

cv::Mat ReadGrey(const fs::path& file) {
  cv::Mat img = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw InputError(file.string() + ": cannot read the image");
  return img;
}

std::vector<double> ReadTimes(const fs::path& file, double scale) {
  std::vector<double> t;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    t.push_back(std::atof(line.c_str()) * scale);
  }
  return t;
}

// Mean of the 5x5 patch around a point (clamped to the image).
double PatchMean(const cv::Mat& img, const cv::Point2f& p) {
  const int x0 = std::clamp(int(std::lround(p.x)) - 2, 0, img.cols - 5);
  const int y0 = std::clamp(int(std::lround(p.y)) - 2, 0, img.rows - 5);
  return cv::mean(img(cv::Rect(x0, y0, 5, 5)))[0];
}

// Squared radius from the image centre, 1 at the corners.
double Radius2(const cv::Point2f& p, const cv::Size& size) {
  const double cx = 0.5 * (size.width - 1), cy = 0.5 * (size.height - 1);
  const double rc2 = (cx + 0.5) * (cx + 0.5) + (cy + 0.5) * (cy + 0.5);
  return ((p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy)) / rc2;
}

}  // namespace

ImageList ListImages(const fs::path& folder) {
  ImageList list;
  fs::path dir = folder;
  std::error_code ec;
  if (fs::is_directory(folder / "image_0", ec)) {
    dir = folder / "image_0";
    list.layout = "kitti";
  } else if (fs::is_directory(folder / "mav0/cam0/data", ec)) {
    dir = folder / "mav0/cam0/data";
    list.layout = "euroc";
  } else {
    list.layout = "folder";
  }
  if (fs::is_directory(dir, ec)) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".png" || ext == ".jpg") list.files.push_back(e.path());
    }
  }
  std::sort(list.files.begin(), list.files.end());
  if (list.files.empty())
    throw InputError(folder.string() +
                     ": expected image_0/, mav0/cam0/data/ or PNG images in the folder");
  if (list.layout == "kitti" && fs::exists(folder / "times.txt")) {
    list.times_s = ReadTimes(folder / "times.txt", 1.0);
  } else if (list.layout == "euroc") {
    for (const auto& f : list.files) list.times_s.push_back(std::atof(f.stem().c_str()) * 1e-9);
  }
  if (list.times_s.size() != list.files.size()) list.times_s.clear();
  return list;
}

double MedianFrameInterval(const ImageList& list) {
  std::vector<double> d;
  for (size_t i = 1; i < list.times_s.size(); ++i)
    d.push_back(list.times_s[i] - list.times_s[i - 1]);
  return Percentile(d, 0.5);
}

void RealismOptions::Check() const {
  Require(max_frames >= 2 && max_frames <= 100000, "--frames: expected 2..100000");
  Require(frame_step >= 1 && frame_step <= 100, "--frame-step: expected 1..100");
}

ImageStats ComputeStats(const ImageList& images, const RealismOptions& o) {
  o.Check();
  ImageStats s;
  const int n = std::min<int>(o.max_frames, int(images.files.size()));
  Require(n >= 2, "realism: expected at least 2 frames");
  std::vector<std::vector<double>> patch_sigma(kNoiseBins);
  cv::Mat mean_image;
  std::vector<double> grad_counts(kGradientMax, 0.0);
  std::vector<double> frame_means;
  std::vector<double> orb_responses;
  std::vector<double> spectrum;
  int spectrum_frames = 0, spectrum_n = 0;
  double klt_sum = 0.0;
  int klt_pairs = 0;
  std::array<double, 3> falloff_normal{0, 0, 0};  // normal equations of log V = a r^2 + b r^4
  std::array<double, 2> falloff_rhs{0, 0};
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  cv::Mat prev;
  for (int k = 0; k < n; ++k) {
    const cv::Mat img = ReadGrey(images.files[size_t(k)]);
    if (k == 0) {
      s.width = img.cols;
      s.height = img.rows;
      mean_image = cv::Mat::zeros(img.size(), CV_64F);
    }
    Require(img.cols == s.width && img.rows == s.height,
            images.files[size_t(k)].string() + ": expected every frame of the same size");
    cv::Mat f;
    img.convertTo(f, CV_32F);
    cv::accumulate(f, mean_image);
    frame_means.push_back(cv::mean(img)[0]);
    // Noise from flat patches: second differences in x and y (the 3x3 kernel of Immerkaer's
    // estimator); for white noise of sigma the filtered value has variance 36 sigma^2.
    cv::Mat lap;
    const cv::Mat kernel = (cv::Mat_<float>(3, 3) << 1, -2, 1, -2, 4, -2, 1, -2, 1);
    cv::filter2D(f, lap, CV_32F, kernel);
    for (int y = 1; y + 8 < img.rows; y += 8) {
      for (int x = 1; x + 8 < img.cols; x += 8) {
        const cv::Rect r(x, y, 8, 8);
        const double m = cv::mean(f(r))[0];
        double mn, mx;
        cv::minMaxLoc(img(r), &mn, &mx);
        if (mn <= 2 || mx >= 253) continue;  // clipped patches hide their noise
        const double ss = cv::norm(lap(r), cv::NORM_L2SQR) / 64.0;
        patch_sigma[size_t(std::clamp(int(m / 16.0), 0, kNoiseBins - 1))].push_back(
            std::sqrt(ss / 36.0));
      }
    }
    // Gradients.
    cv::Mat gx, gy, mag;
    cv::Sobel(f, gx, CV_32F, 1, 0, 3);
    cv::Sobel(f, gy, CV_32F, 0, 1, 3);
    cv::magnitude(gx, gy, mag);
    for (int y = 1; y + 1 < mag.rows; ++y) {
      const float* row = mag.ptr<float>(y);
      for (int x = 1; x + 1 < mag.cols; ++x)
        grad_counts[size_t(std::min(int(row[x]), kGradientMax - 1))] += 1.0;
    }
    // Spectrum of the centre square (every 4th frame).
    if (k % 4 == 0) {
      int size = 1;
      while (size * 2 <= std::min(img.cols, img.rows)) size *= 2;
      spectrum_n = size;
      cv::Mat crop = f(cv::Rect((img.cols - size) / 2, (img.rows - size) / 2, size, size)).clone();
      crop -= cv::mean(crop)[0];
      cv::Mat hann;
      cv::createHanningWindow(hann, crop.size(), CV_32F);
      crop = crop.mul(hann);
      cv::Mat spec;
      cv::dft(crop, spec, cv::DFT_COMPLEX_OUTPUT);
      if (spectrum.empty()) spectrum.assign(size_t(size / 2), 0.0);
      std::vector<double> bin_sum(size_t(size / 2), 0.0), bin_n(size_t(size / 2), 0.0);
      for (int v = 0; v < size; ++v) {
        for (int u = 0; u < size; ++u) {
          const int fu = u <= size / 2 ? u : u - size, fv = v <= size / 2 ? v : v - size;
          const int rad = int(std::lround(std::hypot(fu, fv)));
          if (rad < 1 || rad >= size / 2) continue;
          const cv::Vec2f c = spec.at<cv::Vec2f>(v, u);
          bin_sum[size_t(rad)] += double(c[0]) * c[0] + double(c[1]) * c[1];
          bin_n[size_t(rad)] += 1.0;
        }
      }
      for (size_t i = 1; i < spectrum.size(); ++i)
        if (bin_n[i] > 0) spectrum[i] += bin_sum[i] / bin_n[i];
      ++spectrum_frames;
    }
    // ORB responses (every 2nd frame).
    if (k % 2 == 0) {
      std::vector<cv::KeyPoint> kps;
      orb->detect(img, kps);
      for (const auto& kp : kps) orb_responses.push_back(kp.response);
    }
    // KLT forward-backward on pairs (k - step, k), every 2nd pair.
    if (k >= o.frame_step && k % 2 == 0) {
      const cv::Mat a = ReadGrey(images.files[size_t(k - o.frame_step)]);
      std::vector<cv::Point2f> p0, p1, p2;
      cv::goodFeaturesToTrack(a, p0, 500, 0.01, 8.0);
      if (!p0.empty()) {
        std::vector<uchar> st1, st2;
        std::vector<float> err;
        const cv::Size win(21, 21);
        cv::calcOpticalFlowPyrLK(a, img, p0, p1, st1, err, win, 3);
        cv::calcOpticalFlowPyrLK(img, a, p1, p2, st2, err, win, 3);
        int ok = 0;
        std::vector<std::array<double, 3>> pair_rows;  // (r'^2 - r^2, r'^4 - r^4, log ratio)
        for (size_t i = 0; i < p0.size(); ++i) {
          if (!(st1[i] && st2[i] && std::hypot(p0[i].x - p2[i].x, p0[i].y - p2[i].y) < 1.0))
            continue;
          ++ok;
          const double m0 = PatchMean(a, p0[i]), m1 = PatchMean(img, p1[i]);
          if (m0 < 12 || m1 < 12 || m0 > 245 || m1 > 245) continue;
          const double r0 = Radius2(p0[i], img.size()), r1 = Radius2(p1[i], img.size());
          pair_rows.push_back({r1 - r0, r1 * r1 - r0 * r0, std::log(m1 / m0)});
        }
        // The pair's own brightness change (exposure, light) is removed by centring.
        if (pair_rows.size() >= 10) {
          std::array<double, 3> mean{0, 0, 0};
          for (const auto& row : pair_rows)
            for (int c = 0; c < 3; ++c)
              mean[size_t(c)] += row[size_t(c)] / double(pair_rows.size());
          for (const auto& row : pair_rows) {
            const double u = row[0] - mean[0], v = row[1] - mean[1], w = row[2] - mean[2];
            falloff_normal[0] += u * u;
            falloff_normal[1] += u * v;
            falloff_normal[2] += v * v;
            falloff_rhs[0] += u * w;
            falloff_rhs[1] += v * w;
          }
        }
        klt_sum += double(ok) / double(p0.size());
        ++klt_pairs;
      }
    }
    prev = img;
  }
  s.frames = n;
  // Noise per bin.
  for (int b = 0; b < kNoiseBins; ++b) {
    s.noise_intensity.push_back(16.0 * b + 8.0);
    s.noise_patches.push_back(int(patch_sigma[size_t(b)].size()));
    s.noise_sigma.push_back(Percentile(patch_sigma[size_t(b)], 0.10));
  }
  // Falloff of the mean image.
  mean_image /= double(n);
  const double cx = 0.5 * (s.width - 1), cy = 0.5 * (s.height - 1);
  const double r_corner = std::hypot(cx + 0.5, cy + 0.5);
  std::vector<double> ring_sum(kFalloffBins, 0.0), ring_n(kFalloffBins, 0.0);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const int b =
          std::min(kFalloffBins - 1, int(std::hypot(x - cx, y - cy) / r_corner * kFalloffBins));
      ring_sum[size_t(b)] += mean_image.at<double>(y, x);
      ring_n[size_t(b)] += 1.0;
    }
  const double centre = ring_sum[0] / std::max(1.0, ring_n[0]);
  // Falloff from tracked points: a point seen at radius r in one frame and r' in the next
  // changes brightness by V(r') / V(r); log V = a r^2 + b r^4 fitted over all pairs.
  const double det = falloff_normal[0] * falloff_normal[2] - falloff_normal[1] * falloff_normal[1];
  double fa = 0.0, fb = 0.0;
  if (std::abs(det) > 1e-12) {
    fa = (falloff_rhs[0] * falloff_normal[2] - falloff_rhs[1] * falloff_normal[1]) / det;
    fb = (falloff_normal[0] * falloff_rhs[1] - falloff_normal[1] * falloff_rhs[0]) / det;
  }
  for (int b = 0; b < kFalloffBins; ++b) {
    const double r = (b + 0.5) / kFalloffBins;
    s.falloff_radius.push_back(r);
    s.mean_image_falloff.push_back(
        ring_n[size_t(b)] > 0 ? ring_sum[size_t(b)] / ring_n[size_t(b)] / centre : 0.0);
    s.falloff.push_back(std::exp(fa * r * r + fb * r * r * r * r));
  }
  s.corner_falloff = std::exp(fa + fb);
  // Gradients.
  s.gradient_median = HistPercentile(grad_counts, 0.5);
  s.gradient_p90 = HistPercentile(grad_counts, 0.9);
  {
    // Coarse histogram for the plot: 64 bins of 4 up to 256.
    double total = 0.0;
    for (double c : grad_counts) total += c;
    for (int b = 0; b <= 64; ++b) s.gradient.edges.push_back(4.0 * b);
    s.gradient.counts.assign(64, 0.0);
    for (int i = 0; i < 256; ++i)
      s.gradient.counts[size_t(i / 4)] += grad_counts[size_t(i)] / total;
  }
  // Spectrum slope.
  {
    std::vector<double> lx, ly;
    for (size_t i = 1; i < spectrum.size(); ++i) {
      const double freq = double(i) / spectrum_n;
      s.spectrum_freq.push_back(freq);
      s.spectrum_power.push_back(spectrum[i] / std::max(1, spectrum_frames));
      if (freq >= 1.0 / 64.0 && freq <= 0.25 && spectrum[i] > 0) {
        lx.push_back(std::log(freq));
        ly.push_back(std::log(spectrum[i]));
      }
    }
    double mx = 0, my = 0;
    for (size_t i = 0; i < lx.size(); ++i) {
      mx += lx[i];
      my += ly[i];
    }
    mx /= std::max<size_t>(1, lx.size());
    my /= std::max<size_t>(1, lx.size());
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < lx.size(); ++i) {
      sxy += (lx[i] - mx) * (ly[i] - my);
      sxx += (lx[i] - mx) * (lx[i] - mx);
    }
    s.spectrum_slope = sxx > 0 ? sxy / sxx : 0.0;
  }
  // Brightness change.
  for (size_t i = size_t(o.frame_step); i < frame_means.size(); ++i)
    s.brightness_change.push_back(std::abs(frame_means[i] - frame_means[i - size_t(o.frame_step)]));
  s.brightness_change_median = Percentile(s.brightness_change, 0.5);
  s.brightness_change_p90 = Percentile(s.brightness_change, 0.9);
  // ORB responses, histogram on a log scale.
  s.orb_response_median = Percentile(orb_responses, 0.5);
  s.orb_response_p90 = Percentile(orb_responses, 0.9);
  {
    const double lo = -6.0, hi = -1.0;  // log10 of the Harris score
    const int bins = 40;
    for (int b = 0; b <= bins; ++b)
      s.orb_response.edges.push_back(std::pow(10.0, lo + (hi - lo) * b / bins));
    s.orb_response.counts.assign(bins, 0.0);
    for (double r : orb_responses) {
      if (r <= 0) continue;
      const int b = int((std::log10(r) - lo) / (hi - lo) * bins);
      s.orb_response.counts[size_t(std::clamp(b, 0, bins - 1))] +=
          1.0 / double(orb_responses.size());
    }
  }
  s.klt_survival = klt_pairs ? klt_sum / klt_pairs : 0.0;
  return s;
}

std::vector<Check> Compare(const ImageStats& r, const ImageStats& ref) {
  std::vector<Check> checks;
  auto relative = [&](const std::string& name, double v, double rv, double tol) {
    Check c{name, v, rv, std::to_string(int(std::lround(tol * 100))) + " %", false};
    c.pass = rv != 0.0 && std::abs(v - rv) <= tol * std::abs(rv);
    checks.push_back(c);
  };
  auto absolute = [&](const std::string& name, double v, double rv, double tol) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "+-%g", tol);
    checks.push_back(Check{name, v, rv, buf, std::abs(v - rv) <= tol});
  };
  // Noise: every intensity bin with at least 30 flat patches in both sequences.
  for (size_t b = 0; b < r.noise_sigma.size() && b < ref.noise_sigma.size(); ++b) {
    if (r.noise_patches[b] < 30 || ref.noise_patches[b] < 30) continue;
    relative("noise_sigma@" + std::to_string(int(r.noise_intensity[b])), r.noise_sigma[b],
             ref.noise_sigma[b], 0.25);
  }
  absolute("corner_falloff", r.corner_falloff, ref.corner_falloff, 0.05);
  relative("gradient_median", r.gradient_median, ref.gradient_median, 0.15);
  relative("gradient_p90", r.gradient_p90, ref.gradient_p90, 0.20);
  absolute("spectrum_slope", r.spectrum_slope, ref.spectrum_slope, 0.25);
  relative("brightness_change_median", r.brightness_change_median, ref.brightness_change_median,
           0.35);
  relative("brightness_change_p90", r.brightness_change_p90, ref.brightness_change_p90, 0.35);
  relative("orb_response_median", r.orb_response_median, ref.orb_response_median, 0.25);
  absolute("klt_survival", r.klt_survival, ref.klt_survival, 0.10);
  return checks;
}

}  // namespace abslam::realism
