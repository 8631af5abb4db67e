#include "tools/make_scenes/scene_textures.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

#include "sim/render/procedural.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam::make_scenes {
namespace {

cv::Scalar Shade(const cv::Scalar& c, int delta) {
  return cv::Scalar(c[0] + delta, c[1] + delta, c[2] + delta);
}

std::string RandomWord(cv::RNG& rng, int len) {
  std::string s;
  for (int i = 0; i < len; ++i) s += static_cast<char>('A' + rng.uniform(0, 26));
  return s;
}

// Random blotches of varying shade: surface wear that gives corners at every scale.
void Blotches(cv::Mat& img, int count, int max_r, int spread, cv::RNG& rng) {
  for (int i = 0; i < count; ++i) {
    const cv::Point c(rng.uniform(0, img.cols), rng.uniform(0, img.rows));
    const cv::Vec3b b = img.at<cv::Vec3b>(c);
    const int d = rng.uniform(-spread, spread + 1);
    cv::circle(
        img, c, rng.uniform(1, max_r + 1),
        cv::Scalar(cv::saturate_cast<uint8_t>(b[0] + d), cv::saturate_cast<uint8_t>(b[1] + d),
                   cv::saturate_cast<uint8_t>(b[2] + d)),
        cv::FILLED);
  }
}

void Grain(cv::Mat& img, double sigma, double speckles, cv::RNG& rng) {
  sim::AddGrain(img, sigma, speckles, rng);
}

// The grain over a finished texture (sim::AddGrain).
struct Film {
  double sigma;            // per-pixel noise, grey levels
  double speckle_density;  // share of pixels speckled
};

// A rows x cols texture on the colour `ground`: `paint` draws on it with the texture's seeded
// generator, then the film grain goes over it.
template <typename Paint>
cv::Mat Painted(uint32_t seed, int rows, int cols, const cv::Scalar& ground, const Film& film,
                Paint&& paint) {
  cv::RNG rng(seed);
  cv::Mat img(rows, cols, CV_8UC3, ground);
  paint(img, rng);
  Grain(img, film.sigma, film.speckle_density, rng);
  return img;
}

struct Wear {
  int count, max_radius, spread;  // as Blotches
};

// A plain square surface: the ground colour worn by blotches, then grain.
cv::Mat Worn(uint32_t seed, int side, const cv::Scalar& ground, const Wear& wear,
             const Film& film) {
  return Painted(seed, side, side, ground, film, [&](cv::Mat& img, cv::RNG& rng) {
    Blotches(img, wear.count, wear.max_radius, wear.spread, rng);
  });
}

}  // namespace

cv::Mat Facade(const FacadeLayout& layout, uint32_t seed) {
  cv::RNG rng(seed);
  const int n = 512;
  const cv::Scalar palette[] = {{150, 170, 190}, {120, 135, 165}, {175, 175, 170},
                                {110, 120, 140}, {160, 190, 205}, {135, 150, 150}};
  // Rendered house fronts (lime-washed, white and pale pastel render, as a residential street's):
  // dark panes stand out from them in shade as in sun.
  const cv::Scalar light[] = {{190, 196, 200}, {172, 186, 200}, {200, 202, 194},
                              {178, 186, 190}, {186, 198, 208}, {192, 192, 184}};
  const int pick = rng.uniform(0, 6);
  const cv::Scalar wall = layout.light_render ? light[pick] : palette[pick];
  cv::Mat img(n, n, CV_8UC3, wall);
  Blotches(img, 500, 6, 14, rng);
  Grain(img, 7, 0.002, rng);
  const int ground_h = layout.shop ? n / (layout.floors + 1) + 20 : 0;
  const int floor_h = (n - ground_h) / layout.floors;
  const int col_w = n / layout.columns;
  // Cornice lines between floors.
  for (int f = 0; f <= layout.floors; ++f) {
    const int y = f * floor_h;
    cv::rectangle(img, cv::Rect(0, y, n, 8), Shade(wall, -45), cv::FILLED);
    cv::line(img, {0, y + 9}, {n, y + 9}, Shade(wall, 40), 2);
  }
  // Windows: frames, sills, panes (the glass itself is drawn dark; lit panes are separate quads).
  for (int f = 0; f < layout.floors; ++f) {
    for (int c = 0; c < layout.columns; ++c) {
      const int x0 = c * col_w + col_w / 5, y0 = f * floor_h + floor_h / 4;
      const int ww = col_w * 3 / 5, wh = floor_h / 2;
      cv::rectangle(img, cv::Rect(x0 - 6, y0 - 6, ww + 12, wh + 12), Shade(wall, 55), cv::FILLED);
      cv::rectangle(img, cv::Rect(x0, y0, ww, wh), cv::Scalar(60, 55, 50), cv::FILLED);
      cv::rectangle(img, cv::Rect(x0 - 10, y0 + wh + 6, ww + 20, 7), Shade(wall, -60), cv::FILLED);
      cv::line(img, {x0 + ww / 2, y0}, {x0 + ww / 2, y0 + wh}, Shade(wall, 60), 3);
      cv::line(img, {x0, y0 + wh / 3}, {x0 + ww, y0 + wh / 3}, Shade(wall, 60), 3);
      if (rng.uniform(0, 3) == 0) {  // shutters or a flower box
        cv::rectangle(img, cv::Rect(x0 - 18, y0, 12, wh), cv::Scalar(40, 90, 50), cv::FILLED);
        cv::rectangle(img, cv::Rect(x0 + ww + 6, y0, 12, wh), cv::Scalar(40, 90, 50), cv::FILLED);
      }
    }
  }
  if (layout.shop) {
    const int y0 = n - ground_h;
    cv::rectangle(img, cv::Rect(0, y0, n, ground_h), Shade(wall, -35), cv::FILLED);
    cv::Mat ground = img(cv::Rect(0, y0, n, ground_h));
    Blotches(ground, 200, 4, 18, rng);
    // Shop window, door with handle, house number.
    const int door_x = rng.uniform(n / 8, n - n / 4);
    cv::rectangle(img, cv::Rect(door_x, y0 + 30, 70, ground_h - 30), cv::Scalar(35, 50, 80),
                  cv::FILLED);
    cv::rectangle(img, cv::Rect(door_x + 8, y0 + 40, 54, ground_h / 2 - 20), cv::Scalar(70, 60, 55),
                  cv::FILLED);
    cv::circle(img, {door_x + 58, y0 + ground_h / 2 + 30}, 4, cv::Scalar(180, 200, 210),
               cv::FILLED);
    const int sx0 = door_x > n / 2 ? 24 : door_x + 100;
    const int sx1 = door_x > n / 2 ? door_x - 30 : n - 24;
    cv::rectangle(img, cv::Rect(sx0, y0 + 40, sx1 - sx0, ground_h - 70), cv::Scalar(75, 65, 55),
                  cv::FILLED);
    for (int k = 0; k < 6; ++k) {  // goods behind the glass
      const cv::Point p(rng.uniform(sx0 + 5, std::max(sx0 + 6, sx1 - 30)),
                        rng.uniform(y0 + 60, y0 + ground_h - 60));
      cv::rectangle(img, cv::Rect(p, cv::Size(rng.uniform(10, 30), rng.uniform(10, 40))),
                    cv::Scalar(rng.uniform(40, 220), rng.uniform(40, 220), rng.uniform(40, 220)),
                    cv::FILLED);
    }
    cv::rectangle(img, cv::Rect(sx0, y0 + 40, sx1 - sx0, ground_h - 70), cv::Scalar(200, 200, 200),
                  4);
    cv::putText(img, std::to_string(rng.uniform(1, 120)), {door_x + 20, y0 + 24},
                cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(240, 240, 240), 2, cv::LINE_AA);
  }
  return img;
}

cv::Mat SideWall(uint32_t seed) {
  return Painted(seed, 256, 256, {140, 150, 160}, {8, 0.003}, [](cv::Mat& img, cv::RNG& rng) {
    Blotches(img, 300, 5, 20, rng);
    for (int y = 0; y < 256; y += 64) {
      cv::line(img, {0, y}, {256, y}, cv::Scalar(95, 100, 110), 3);
    }
    for (int x = 0; x < 256; x += 128) {
      cv::line(img, {x, 0}, {x, 256}, cv::Scalar(95, 100, 110), 2);
    }
  });
}

cv::Mat Roof(uint32_t seed) { return Worn(seed, 256, {70, 72, 78}, {400, 4, 25}, {12, 0.006}); }

cv::Mat Glass(uint32_t seed) {
  return Painted(seed, 256, 256, {70, 60, 50}, {5, 0.001}, [](cv::Mat& img, cv::RNG& rng) {
    // Reflections: bright diagonal bands; curtains: soft coloured panels.
    for (int i = 0; i < 5; ++i) {
      const int x = rng.uniform(-100, 256);
      const cv::Point pts[4] = {{x, 0}, {x + 40, 0}, {x + 120, 256}, {x + 80, 256}};
      cv::fillConvexPoly(img, pts, 4, cv::Scalar(120, 115, 110));
    }
    for (int i = 0; i < 3; ++i) {
      const int x = rng.uniform(0, 200);
      cv::rectangle(img, cv::Rect(x, 0, rng.uniform(20, 60), rng.uniform(80, 256)),
                    cv::Scalar(rng.uniform(60, 200), rng.uniform(60, 200), rng.uniform(60, 200)),
                    cv::FILLED);
    }
  });
}

cv::Mat Signs(uint32_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(512, 512, CV_8UC3);
  for (int k = 0; k < 4; ++k) {
    const cv::Rect r(0, k * 128, 512, 128);
    const cv::Scalar bg(rng.uniform(20, 200), rng.uniform(20, 200), rng.uniform(20, 200));
    img(r).setTo(bg);
    cv::rectangle(img, r, cv::Scalar(230, 230, 230), 6);
    const std::string word = RandomWord(rng, rng.uniform(4, 8));
    cv::putText(img, word, {20, k * 128 + 88}, cv::FONT_HERSHEY_DUPLEX, 2.2,
                cv::Scalar(255 - bg[0], 255 - bg[1], 255 - bg[2]), 5, cv::LINE_AA);
  }
  return img;
}

cv::Mat CarBody(uint32_t seed) {
  // Atlas: left half = side view (windows on top, door seams, wheel arches), right = top/ends.
  return Painted(seed, 256, 512, {215, 215, 215}, {4, 0.0005}, [](cv::Mat& img, cv::RNG& rng) {
    const cv::Scalar glass(50, 45, 40), seam(90, 90, 90);
    cv::rectangle(img, cv::Rect(30, 20, 200, 70), glass, cv::FILLED);
    cv::line(img, {125, 20}, {125, 90}, seam, 6);
    cv::line(img, {125, 90}, {125, 230}, seam, 2);
    cv::line(img, {50, 95}, {50, 230}, seam, 2);
    cv::line(img, {205, 95}, {205, 230}, seam, 2);
    cv::rectangle(img, cv::Rect(85, 120, 24, 8), cv::Scalar(160, 160, 160), cv::FILLED);
    cv::rectangle(img, cv::Rect(165, 120, 24, 8), cv::Scalar(160, 160, 160), cv::FILLED);
    cv::rectangle(img, cv::Rect(0, 200, 256, 14), cv::Scalar(70, 70, 70), cv::FILLED);
    // Ends: lights and number plate.
    cv::rectangle(img, cv::Rect(256, 0, 256, 256), cv::Scalar(205, 205, 205), cv::FILLED);
    cv::rectangle(img, cv::Rect(276, 40, 216, 70), glass, cv::FILLED);
    cv::rectangle(img, cv::Rect(270, 140, 50, 26), cv::Scalar(40, 40, 200), cv::FILLED);
    cv::rectangle(img, cv::Rect(442, 140, 50, 26), cv::Scalar(40, 40, 200), cv::FILLED);
    cv::rectangle(img, cv::Rect(340, 170, 82, 26), cv::Scalar(240, 240, 240), cv::FILLED);
    cv::putText(img, RandomWord(rng, 2) + std::to_string(rng.uniform(100, 999)), {344, 190},
                cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
  });
}

cv::Mat Tyre(uint32_t seed) {
  return Painted(seed, 64, 128, {30, 30, 32}, {6, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int x = 0; x < 128; x += 8) cv::line(img, {x, 0}, {x + 4, 64}, cv::Scalar(60, 60, 62), 2);
  });
}

cv::Mat Bark(uint32_t seed) {
  return Painted(seed, 128, 128, {40, 60, 80}, {10, 0.004}, [](cv::Mat& img, cv::RNG& rng) {
    for (int i = 0; i < 40; ++i) {
      const int x = rng.uniform(0, 128);
      cv::line(img, {x, 0}, {x + rng.uniform(-10, 10), 128}, cv::Scalar(20, 30, 45),
               rng.uniform(1, 4));
    }
  });
}

cv::Mat Leaves(uint32_t seed) {
  return Painted(seed, 256, 256, {25, 60, 30}, {8, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int i = 0; i < 1800; ++i) {
      const cv::Point c(rng.uniform(0, 256), rng.uniform(0, 256));
      const int g = rng.uniform(60, 170);
      cv::ellipse(img, c, cv::Size(rng.uniform(2, 6), rng.uniform(1, 3)), rng.uniform(0, 180), 0,
                  360, cv::Scalar(g / 3, g, g / 2 + rng.uniform(0, 30)), cv::FILLED);
    }
  });
}

cv::Mat Metal(uint32_t seed) { return Worn(seed, 64, {120, 122, 125}, {40, 3, 30}, {6, 0.0}); }

cv::Mat TrafficSigns(uint32_t seed) {
  return Painted(seed, 128, 512, {230, 230, 230}, {3, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int k = 0; k < 4; ++k) {
      const cv::Point c(k * 128 + 64, 64);
      if (k == 0) {
        cv::circle(img, c, 58, cv::Scalar(30, 30, 200), cv::FILLED);
        cv::circle(img, c, 44, cv::Scalar(240, 240, 240), cv::FILLED);
        cv::putText(img, "30", {c.x - 34, c.y + 18}, cv::FONT_HERSHEY_DUPLEX, 1.6,
                    cv::Scalar(10, 10, 10), 4);
      } else if (k == 1) {
        cv::rectangle(img, cv::Rect(k * 128 + 6, 6, 116, 116), cv::Scalar(160, 80, 20), cv::FILLED);
        cv::putText(img, "P", {c.x - 26, c.y + 28}, cv::FONT_HERSHEY_DUPLEX, 2.6,
                    cv::Scalar(250, 250, 250), 6);
      } else if (k == 2) {
        const cv::Point tri[3] = {{c.x, 8}, {c.x + 60, 118}, {c.x - 60, 118}};
        cv::fillConvexPoly(img, tri, 3, cv::Scalar(30, 30, 200));
        const cv::Point in[3] = {{c.x, 34}, {c.x + 40, 106}, {c.x - 40, 106}};
        cv::fillConvexPoly(img, in, 3, cv::Scalar(240, 240, 240));
        cv::rectangle(img, cv::Rect(c.x - 22, 84, 44, 12), cv::Scalar(10, 10, 10), cv::FILLED);
      } else {
        cv::circle(img, c, 58, cv::Scalar(170, 90, 20), cv::FILLED);
        cv::arrowedLine(img, {c.x - 35, c.y}, {c.x + 35, c.y}, cv::Scalar(250, 250, 250), 10,
                        cv::LINE_AA, 0, 0.4);
      }
    }
  });
}

cv::Mat Brick(uint32_t seed) {
  return Painted(seed, 256, 256, {150, 160, 165}, {7, 0.002}, [](cv::Mat& img, cv::RNG& rng) {
    const int bw = 32, bh = 12;  // 25 cm x 9 cm at 2 m per tile
    for (int r = 0; r * bh < 256; ++r) {
      for (int c = -1; c * bw < 256; ++c) {
        const int x = c * bw + (r % 2) * bw / 2;
        const cv::Scalar col(rng.uniform(40, 70), rng.uniform(55, 85), rng.uniform(120, 170));
        cv::rectangle(img, cv::Rect(x + 1, r * bh + 1, bw - 2, bh - 2), col, cv::FILLED);
      }
    }
  });
}

cv::Mat Hedge(uint32_t seed) {
  return Painted(seed, 256, 256, {20, 50, 25}, {8, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int i = 0; i < 2500; ++i) {
      const cv::Point c(rng.uniform(0, 256), rng.uniform(0, 256));
      const int g = rng.uniform(50, 150);
      cv::circle(img, c, rng.uniform(1, 4), cv::Scalar(g / 4, g, g / 3), cv::FILLED);
    }
  });
}

cv::Mat Wood(uint32_t seed) {
  return Painted(seed, 128, 128, {60, 100, 150}, {6, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int y = 0; y < 128; y += 3) {
      cv::line(img, {0, y}, {128, y + rng.uniform(-2, 3)}, cv::Scalar(45, 80, 125), 1);
    }
    for (int i = 0; i < 4; ++i) {
      cv::ellipse(img, {rng.uniform(0, 128), rng.uniform(0, 128)}, {8, 3}, 0, 0, 360,
                  cv::Scalar(30, 55, 90), 2);
    }
  });
}

cv::Mat Lawn(uint32_t seed) {
  // Every column is a mowing stripe: the ground colour is the dark stripe's.
  return Painted(seed, 256, 256, {40, 115, 65}, {10, 0.0}, [](cv::Mat& img, cv::RNG& rng) {
    for (int x = 0; x < 256; ++x) {
      const bool light = (x / 32) % 2 == 0;
      img.col(x).setTo(light ? cv::Scalar(50, 140, 80) : cv::Scalar(40, 115, 65));
    }
    Blotches(img, 1200, 2, 35, rng);
    for (int i = 0; i < 40; ++i) {  // daisies and leaves
      cv::circle(img, {rng.uniform(0, 256), rng.uniform(0, 256)}, 2, cv::Scalar(230, 235, 240),
                 cv::FILLED);
    }
  });
}

cv::Mat OfficeFacade(uint32_t seed) {
  return Painted(seed, 512, 512, {175, 178, 180}, {5, 0.001}, [](cv::Mat& img, cv::RNG& rng) {
    Blotches(img, 300, 5, 12, rng);
    // Curtain wall: panes of slightly different tints with mullions.
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) {
        const cv::Rect pane(c * 64 + 6, r * 64 + 10, 52, 44);
        const int t = rng.uniform(-25, 25);
        img(pane).setTo(cv::Scalar(110 + t, 95 + t, 80 + t));
        if (rng.uniform(0, 4) == 0) {
          cv::rectangle(img, cv::Rect(pane.x + 4, pane.y + 4, 20, 36), cv::Scalar(150, 150, 140),
                        cv::FILLED);
        }
      }
    }
    cv::rectangle(img, cv::Rect(200, 400, 112, 112), cv::Scalar(60, 55, 50), cv::FILLED);
    cv::putText(img, "BUILDING " + std::string(1, static_cast<char>('A' + rng.uniform(0, 8))),
                {130, 390}, cv::FONT_HERSHEY_DUPLEX, 1.3, cv::Scalar(40, 40, 40), 3, cv::LINE_AA);
  });
}

void WritePng(const std::filesystem::path& path, const cv::Mat& img) {
  std::vector<uint8_t> bytes;
  Require(cv::imencode(".png", img, bytes, {cv::IMWRITE_PNG_COMPRESSION, 9}),
          "cannot encode " + path.string());
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace abslam::make_scenes
