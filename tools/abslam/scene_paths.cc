#include "tools/abslam/scene_paths.h"

#include "slam/util/error.h"

namespace abslam::cli {

namespace fs = std::filesystem;

std::vector<fs::path> SceneRoots(const fs::path& scenario_path) {
  std::vector<fs::path> roots;
  std::error_code ec;
  const fs::path scenario_dir = fs::absolute(scenario_path, ec).parent_path();
  roots.push_back(scenario_dir / "scenes");
  roots.push_back((scenario_dir / ".." / "scenes").lexically_normal());
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    roots.push_back(
        (exe.parent_path() / ABSLAM_INSTALL_BIN_TO_DATA / "abslam" / "scenes").lexically_normal());
  }
#ifdef ABSLAM_DEFAULT_SCENES_ROOT
  roots.push_back(fs::path(ABSLAM_DEFAULT_SCENES_ROOT));
#endif
  return roots;
}

fs::path FindScenesRoot(const fs::path& scenario_path, const std::string& scene) {
  const std::vector<fs::path> roots = SceneRoots(scenario_path);
  std::string searched;
  for (const fs::path& root : roots) {
    std::error_code ec;
    if (fs::is_regular_file(root / scene / "scene.yaml", ec)) return root;
    searched += (searched.empty() ? "" : ", ") + root.string();
  }
  throw InputError(scenario_path.string() + ": scene '" + scene + "' not found: no " + scene +
                   "/scene.yaml under " + searched + " (give the folder with --scenes DIR)");
}

}  // namespace abslam::cli
