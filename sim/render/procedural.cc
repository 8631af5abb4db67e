#include "sim/render/procedural.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace abslam::sim {
namespace {

// Smooth value noise in [-1, 1] at the given cell size, tiling.
cv::Mat LowFrequency(int w, int h, int cells, cv::RNG& rng) {
  cv::Mat small(cells, cells, CV_32F);
  rng.fill(small, cv::RNG::UNIFORM, -1.0, 1.0);
  // Tile: pad with wrapped borders before the resize.
  cv::Mat padded;
  cv::copyMakeBorder(small, padded, 1, 1, 1, 1, cv::BORDER_WRAP);
  cv::Mat big;
  const double sx = double(w) / cells, sy = double(h) / cells;
  cv::resize(padded, big, cv::Size(int(std::lround(w + 2 * sx)), int(std::lround(h + 2 * sy))), 0,
             0, cv::INTER_CUBIC);
  return big(cv::Rect(int(std::lround(sx)), int(std::lround(sy)), w, h)).clone();
}

void Modulate(cv::Mat& bgr, const cv::Mat& field, double amount) {
  for (int y = 0; y < bgr.rows; ++y) {
    auto* p = bgr.ptr<cv::Vec3b>(y);
    const float* f = field.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const double m = 1.0 + amount * f[x];
      for (int c = 0; c < 3; ++c) p[x][c] = cv::saturate_cast<uint8_t>(p[x][c] * m);
    }
  }
}

}  // namespace

Texture TextureFromBgr(const cv::Mat& bgr, const std::string& name, const cv::Mat& alpha) {
  Texture t;
  t.name = name;
  t.width = bgr.cols;
  t.height = bgr.rows;
  t.rgba.resize(static_cast<size_t>(t.width) * t.height * 4);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* p = bgr.ptr<cv::Vec3b>(y);
    const uint8_t* a = alpha.empty() ? nullptr : alpha.ptr<uint8_t>(y);
    uint8_t* o = t.rgba.data() + static_cast<size_t>(y) * t.width * 4;
    for (int x = 0; x < bgr.cols; ++x) {
      o[4 * x + 0] = p[x][2];
      o[4 * x + 1] = p[x][1];
      o[4 * x + 2] = p[x][0];
      o[4 * x + 3] = a ? a[x] : 255;
    }
  }
  return t;
}

void AddGrain(cv::Mat& bgr, double sigma, double speckle_density, cv::RNG& rng) {
  cv::Mat noise(bgr.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  for (int y = 0; y < bgr.rows; ++y) {
    auto* p = bgr.ptr<cv::Vec3b>(y);
    const float* n = noise.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      for (int c = 0; c < 3; ++c) p[x][c] = cv::saturate_cast<uint8_t>(p[x][c] + n[x]);
    }
  }
  const int speckles = static_cast<int>(speckle_density * bgr.total());
  for (int i = 0; i < speckles; ++i) {
    const cv::Point c(rng.uniform(0, bgr.cols), rng.uniform(0, bgr.rows));
    const int r = rng.uniform(1, 3);
    const double delta =
        rng.uniform(-1.0, 1.0) > 0 ? rng.uniform(35.0, 80.0) : -rng.uniform(30.0, 60.0);
    const cv::Vec3b base = bgr.at<cv::Vec3b>(c);
    const cv::Scalar col(cv::saturate_cast<uint8_t>(base[0] + delta),
                         cv::saturate_cast<uint8_t>(base[1] + delta),
                         cv::saturate_cast<uint8_t>(base[2] + delta));
    cv::circle(bgr, c, r, col, cv::FILLED, cv::LINE_8);
  }
}

cv::Mat MakeRoadSurface(int lanes, double width_m, double length_m, uint64_t seed, double grain) {
  cv::RNG rng(seed * 7919 + 1);
  const int w = 512, h = 1024;
  const double px_per_m_x = w / width_m, px_per_m_y = h / length_m;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(82, 84, 86));
  Modulate(img, LowFrequency(w, h, 8, rng), 0.12);
  // Repaired patches with sharp edges: corners for the feature detector.
  for (int i = 0; i < 10; ++i) {
    const int pw = rng.uniform(30, 140), ph = rng.uniform(40, 200);
    const cv::Point p0(rng.uniform(0, w - pw), rng.uniform(0, h - ph));
    const int shade = rng.uniform(-28, 20);
    cv::rectangle(img, cv::Rect(p0, cv::Size(pw, ph)),
                  cv::Scalar(82 + shade, 84 + shade, 86 + shade), cv::FILLED);
  }
  // Cracks: dark random walks.
  for (int i = 0; i < 14; ++i) {
    cv::Point p(rng.uniform(0, w), rng.uniform(0, h));
    double dir = rng.uniform(0.0, 6.283);
    for (int k = 0; k < 30; ++k) {
      dir += rng.gaussian(0.5);
      const cv::Point q(p.x + int(6 * std::cos(dir)), p.y + int(6 * std::sin(dir)));
      cv::line(img, p, q, cv::Scalar(40, 41, 42), 1, cv::LINE_8);
      p = q;
    }
  }
  AddGrain(img, 14.0 * grain, 0.004 * grain, rng);
  // Markings (slightly worn: grain applied on top at lower strength below).
  const cv::Scalar white(215, 218, 220);
  const int line_w = std::max(3, int(std::lround(0.12 * px_per_m_x)));
  const int edge = int(std::lround(0.25 * px_per_m_x));
  cv::rectangle(img, cv::Rect(edge, 0, line_w, h), white, cv::FILLED);
  cv::rectangle(img, cv::Rect(w - edge - line_w, 0, line_w, h), white, cv::FILLED);
  const double period_m = length_m / std::max(1.0, std::round(length_m / 8.0));
  for (int k = 1; k < lanes; ++k) {
    const int x = int(std::lround(double(k) / lanes * w)) - line_w / 2;
    for (double s = 0; s < length_m - 1e-6; s += period_m) {
      const int y0 = int(std::lround(s * px_per_m_y));
      const int y1 = int(std::lround((s + 3.0) * px_per_m_y));
      cv::rectangle(img, cv::Rect(x, y0, line_w, y1 - y0), white, cv::FILLED);
    }
  }
  AddGrain(img, 6.0 * grain, 0.002 * grain, rng);
  return img;
}

cv::Mat MakeShoulder(uint64_t seed) {
  cv::RNG rng(seed * 104729 + 3);
  const int n = 512;
  const double px_per_m = n / kShoulderTileM;
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(150, 152, 155));
  // Slabs of 0.5 m x 0.5 m (staggered rows), each its own shade, dark joints.
  const int slab = int(px_per_m * 0.5);
  for (int r = 0; r * slab < n; ++r) {
    const int off = (r % 2) * slab / 2;
    for (int c = -1; c * slab < n; ++c) {
      const int shade = rng.uniform(-22, 22);
      const cv::Rect rect(c * slab + off, r * slab, slab, slab);
      cv::rectangle(img, rect, cv::Scalar(150 + shade, 152 + shade, 156 + shade), cv::FILLED);
      cv::rectangle(img, rect, cv::Scalar(85, 86, 88), 2);
    }
  }
  Modulate(img, LowFrequency(n, n, 6, rng), 0.10);
  AddGrain(img, 10.0, 0.003, rng);
  return img;
}

cv::Mat MakeGround(uint64_t seed) {
  cv::RNG rng(seed * 15485863 + 5);
  const int n = 512;
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(48, 105, 78));
  // Dirt patches and darker clumps of different sizes.
  const cv::Mat field = LowFrequency(n, n, 10, rng);
  for (int y = 0; y < n; ++y) {
    auto* p = img.ptr<cv::Vec3b>(y);
    const float* f = field.ptr<float>(y);
    for (int x = 0; x < n; ++x) {
      const double t = std::clamp(0.5 + 0.9 * f[x], 0.0, 1.0);  // 1 = dirt
      const cv::Vec3d grass(45, 110, 75), dirt(70, 105, 125);
      const cv::Vec3d c = grass * (1 - t) + dirt * t;
      p[x] = cv::Vec3b(uint8_t(c[0]), uint8_t(c[1]), uint8_t(c[2]));
    }
  }
  // Large clumps and stones first (they survive mipmapping at grazing angles), then small ones.
  for (int i = 0; i < 260; ++i) {
    const cv::Point c(rng.uniform(0, n), rng.uniform(0, n));
    const int shade = rng.uniform(0, 2) ? rng.uniform(35, 70) : -rng.uniform(30, 45);
    const cv::Vec3b b = img.at<cv::Vec3b>(c);
    const cv::Size axes(rng.uniform(4, 14), rng.uniform(3, 9));
    cv::ellipse(img, c, axes, rng.uniform(0, 180), 0, 360,
                cv::Scalar(cv::saturate_cast<uint8_t>(b[0] + shade),
                           cv::saturate_cast<uint8_t>(b[1] + shade),
                           cv::saturate_cast<uint8_t>(b[2] + shade)),
                cv::FILLED);
  }
  for (int i = 0; i < 900; ++i) {
    const cv::Point c(rng.uniform(0, n), rng.uniform(0, n));
    const int shade = rng.uniform(-40, 45);
    const cv::Vec3b b = img.at<cv::Vec3b>(c);
    cv::circle(img, c, rng.uniform(1, 5),
               cv::Scalar(cv::saturate_cast<uint8_t>(b[0] + shade),
                          cv::saturate_cast<uint8_t>(b[1] + shade),
                          cv::saturate_cast<uint8_t>(b[2] + shade)),
               cv::FILLED);
  }
  AddGrain(img, 16.0, 0.004, rng);
  return img;
}

}  // namespace abslam::sim
