// Where `abslam generate` finds a scenario's scene, scenes/<name>/scene.yaml with its meshes and
// textures (docs/formats.md#scenes). The roots are searched in this order, and the first
// that holds the scene is used:
//   1. beside the scenario: <scenario folder>/scenes, then <scenario folder>/../scenes (a
//      scenario of the source tree's scenarios/, or of an installed share/abslam/scenarios/);
//   2. the install prefix: <folder of the abslam executable>/../share/abslam/scenes;
//   3. the source tree the program was built from (its scenes/), when it is still there.
// `generate --scenes DIR` replaces the search with DIR.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace abslam::cli {

// The candidate roots for a scenario file, in search order (they need not exist).
std::vector<std::filesystem::path> SceneRoots(const std::filesystem::path& scenario_path);

// The first root holding <scene>/scene.yaml. Throws InputError naming the scene and every root
// searched when none does.
std::filesystem::path FindScenesRoot(const std::filesystem::path& scenario_path,
                                     const std::string& scene);

}  // namespace abslam::cli
