// Writes preview frames of a scene under every condition, for looking at them:
//   render_preview <scenes_root> <scene> <out_dir> [x_m] [exposure_subframes] [render|reproject]
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sim/render/contact_sheet.h"
#include "sim/render/scene_renderer.h"
#include "sim/render/synthetic_road.h"

using namespace abslam;
using namespace abslam::sim;

int main(int argc, char** argv) {
  if (argc < 4) return 1;
  const double x = argc > 4 ? std::stod(argv[4]) : 30.0;
  const int subframes = argc > 5 ? std::stoi(argv[5]) : 1;
  const RoadGeometry road =
      MakeSyntheticRoad({{-50.0, 0.0}, {150.0, 0.0}, {250.0, 60.0}, {300.0, 160.0}});
  Eigen::Matrix3d world_from_level;
  world_from_level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<cv::Mat> frames;
  std::vector<std::string> labels;
  for (const char* time : {"day", "night"}) {
    for (const char* weather : {"clear", "rain", "snow"}) {
      RendererOptions o;
      o.camera = PinholeCamera::FromHfov(640, 480, 90.0);
      o.scenes_root = argv[1];
      o.scene = argv[2];
      o.time_of_day = time;
      o.weather = weather;
      o.seed = 3;
      if (argc > 6) o.blur = argv[6];
      SceneRenderer r(o, road);
      std::vector<Rigid3d> poses;
      for (int k = 0; k < subframes; ++k) {
        // 8 ms at 10 m/s and 60 deg/s pitch (a bump).
        const double dx = subframes > 1 ? 0.08 * (k / double(subframes - 1) - 0.5) : 0.0;
        const double dp = subframes > 1 ? 0.0084 * (k / double(subframes - 1) - 0.5) : 0.0;
        const Eigen::Matrix3d shake =
            Eigen::AngleAxisd(dp, Eigen::Vector3d::UnitX()).toRotationMatrix();
        poses.emplace_back(Eigen::Matrix3d(world_from_level * pitch * shake),
                           Eigen::Vector3d(x + dx, 1.5, 1.6));
      }
      const cv::Mat img = r.RenderExposure(poses, 0);
      cv::imwrite(std::string(argv[3]) + "/" + argv[2] + "_" + time + "_" + weather +
                      (argc > 6 ? std::string("_") + argv[6] : "") + ".png",
                  img);
      frames.push_back(img);
      labels.push_back(std::string(time) + " " + weather + " gain " +
                       std::to_string(r.last_gain()));
    }
  }
  ContactSheetOptions sheet;
  sheet.columns = 3;
  sheet.thumb_width = 400;
  sheet.title = std::string(argv[2]) + " at x = " + std::to_string(x) + ", " +
                std::to_string(subframes) + " sub-frames " + (argc > 6 ? argv[6] : "");
  cv::imwrite(std::string(argv[3]) + "/" + argv[2] + "_sheet" +
                  (argc > 6 ? std::string("_") + argv[6] : "") + ".png",
              MakeContactSheet(frames, labels, sheet));
  return 0;
}
