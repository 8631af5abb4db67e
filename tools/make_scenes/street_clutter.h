// The near-field clutter of the "street" scene: the things that line a residential street
// between the parked cars and the house fronts (picket fences, low garden walls with railings,
// hedges, wheelie bins, parked bicycles), as OBJ + MTL with their own textures.
#pragma once

#include <filesystem>
#include <string>

namespace abslam::make_scenes {

// Writes fence(_far), garden_wall(_far), hedge_0, hedge_1, bin_0, bin_1 and bicycle (.obj +
// .mtl) and their textures (wood.png, brick.png, hedge.png) into dir. `shared` prefixes the
// textures the clutter shares with another scene (metal.png, side_wall.png, tyre.png).
void WriteStreetClutter(const std::filesystem::path& dir, const std::string& shared);

}  // namespace abslam::make_scenes
