// Scene folders: the assets named by scene.yaml (scene_description.h) loaded with assimp, their
// textures, materials merged, and the seeded placement of rows of assets and street lamps along
// the road centreline.
#include "sim/render/scene_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <future>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>

#include "sim/render/scene_description.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace fs = std::filesystem;
namespace {

// An asset in its own frame: z up, +y = front (faces the road), x along the road.
struct Asset {
  SceneGeometry geometry;
  float half_length_m = 0.f;  // extent along x, for spacing
  // Extent in x and y of the vertices below kFootprintHeightM (empty: lo > hi).
  Eigen::Vector2f footprint_lo{1e9f, 1e9f}, footprint_hi{-1e9f, -1e9f};
};

Texture LoadTexture(const fs::path& path, const fs::path& referenced_by) {
  Require(fs::is_regular_file(path),
          "missing texture '" + path.string() + "' (used by '" + referenced_by.string() + "')");
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  Require(!img.empty(), "cannot decode texture '" + path.string() + "'");
  Texture t;
  t.name = path.string();
  t.width = img.cols;
  t.height = img.rows;
  t.rgba.resize(static_cast<size_t>(img.cols) * img.rows * 4);
  Require(img.depth() == CV_8U, "texture '" + path.string() + "' must be 8-bit");
  for (int y = 0; y < img.rows; ++y) {
    const uint8_t* p = img.ptr<uint8_t>(y);
    uint8_t* o = t.rgba.data() + static_cast<size_t>(y) * img.cols * 4;
    const int ch = img.channels();
    for (int x = 0; x < img.cols; ++x) {
      if (ch == 1) {
        o[4 * x] = o[4 * x + 1] = o[4 * x + 2] = p[x];
        o[4 * x + 3] = 255;
      } else {
        o[4 * x + 0] = p[ch * x + 2];
        o[4 * x + 1] = p[ch * x + 1];
        o[4 * x + 2] = p[ch * x + 0];
        o[4 * x + 3] = ch == 4 ? p[ch * x + 3] : 255;
      }
    }
  }
  return t;
}

// Material conventions by name: "*window*" glows at night, "*lamp*" glows at night,
// "*roof*" / "*leaves*" take full snow, "*glass*" / "*paint*" are shiny.
// Decoded textures by normalised path: asset files share textures (walls, metal, glass, bark),
// each is decoded once per loading thread.
using TextureCache = std::map<std::string, Texture>;

Material ConvertMaterial(const aiMaterial* am, const fs::path& mesh_file, const Appearance& look,
                         std::map<std::string, int>& texture_index, TextureCache& cache,
                         SceneGeometry& geometry) {
  Material m;
  aiString name;
  am->Get(AI_MATKEY_NAME, name);
  const std::string n = name.C_Str();
  aiColor3D kd(1, 1, 1);
  if (am->Get(AI_MATKEY_COLOR_DIFFUSE, kd) == AI_SUCCESS) m.base_color = {kd.r, kd.g, kd.b};
  aiColor3D ke(0, 0, 0);
  if (am->Get(AI_MATKEY_COLOR_EMISSIVE, ke) == AI_SUCCESS) m.emissive = {ke.r, ke.g, ke.b};
  aiString tex_path;
  if (am->GetTexture(aiTextureType_DIFFUSE, 0, &tex_path) == AI_SUCCESS) {
    const fs::path p = mesh_file.parent_path() / tex_path.C_Str();
    const std::string key = p.lexically_normal().string();
    auto it = texture_index.find(key);
    if (it == texture_index.end()) {
      auto cached = cache.find(key);
      if (cached == cache.end()) cached = cache.emplace(key, LoadTexture(p, mesh_file)).first;
      geometry.textures.push_back(cached->second);
      geometry.textures.back().name = p.string();  // as this file spells it
      it = texture_index.emplace(key, static_cast<int>(geometry.textures.size()) - 1).first;
    }
    m.texture = it->second;
    const Texture& t = geometry.textures[m.texture];
    for (size_t i = 3; i < t.rgba.size(); i += 4) {
      if (t.rgba[i] < 128) {
        m.alpha_test = true;
        break;
      }
    }
  }
  const auto has = [&](const char* s) { return n.find(s) != std::string::npos; };
  if (has("window")) {
    m.emissive = look.night ? Eigen::Vector3f(0.30f, 0.24f, 0.14f) : Eigen::Vector3f::Zero();
    m.specular = 0.3f;
  }
  if (has("lamp"))
    m.emissive = look.night ? Eigen::Vector3f(6.f, 5.5f, 4.f) : Eigen::Vector3f::Zero();
  if (has("glass") || has("paint")) m.specular = 0.4f;
  m.snow_cover = (has("roof") || has("leaves") || has("hedge")) ? 1.0f : 0.8f;
  // Draw order (early depth rejection on llvmpipe): small near things (cars, trees, poles)
  // first, then what sits just in front of facades (window panes, shop signs), the facades,
  // and last the walls and roofs behind the facade plane, seen only through gaps.
  if (has("wall") || has("roof")) {
    m.draw_order = 0;
  } else if (has("facade") || has("office")) {
    m.draw_order = -1;
  } else if (has("window") || n == "sign") {
    m.draw_order = -2;
  } else {
    m.draw_order = -3;
  }
  m.wet_response = has("glass") ? 0.3f : 0.7f;
  return m;
}

Asset LoadAsset(const fs::path& file, const Appearance& look, TextureCache& cache) {
  Require(fs::is_regular_file(file), "missing mesh '" + file.string() + "'");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                           aiProcess_JoinIdenticalVertices |
                                           aiProcess_PreTransformVertices | aiProcess_FlipUVs);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
    throw InputError("broken mesh '" + file.string() +
                     "': " + (scene == nullptr ? importer.GetErrorString() : "no meshes"));
  }
  Asset asset;
  std::map<std::string, int> texture_index;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    asset.geometry.materials.push_back(
        ConvertMaterial(scene->mMaterials[i], file, look, texture_index, cache, asset.geometry));
  }
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    Mesh m;
    m.material = static_cast<int>(am->mMaterialIndex);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      m.positions.emplace_back(p.x, p.y, p.z);
      asset.half_length_m = std::max(asset.half_length_m, std::abs(p.x));
      if (p.z < kFootprintHeightM) {
        asset.footprint_lo = asset.footprint_lo.cwiseMin(Eigen::Vector2f(p.x, p.y));
        asset.footprint_hi = asset.footprint_hi.cwiseMax(Eigen::Vector2f(p.x, p.y));
      }
      const aiVector3D n = am->mNormals ? am->mNormals[v] : aiVector3D(0, 0, 1);
      m.normals.emplace_back(n.x, n.y, n.z);
      const aiVector3D t = am->mTextureCoords[0] ? am->mTextureCoords[0][v] : aiVector3D(0, 0, 0);
      m.uvs.emplace_back(t.x, t.y);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      if (am->mFaces[f].mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) m.indices.push_back(am->mFaces[f].mIndices[k]);
    }
    asset.geometry.meshes.push_back(std::move(m));
  }
  return asset;
}

// Distance from p to the nearest centreline sample (horizontal).
double DistanceToRoad(const Eigen::Vector3d& p, const std::vector<CenterlineSample>& c) {
  double best = 1e30;
  for (const CenterlineSample& s : c) {
    best = std::min(best, (p - s.position).head<2>().squaredNorm());
  }
  return std::sqrt(best);
}

// Whether the footprint of `asset` turned by r and put at p keeps `clearance_m` beyond the
// edge of a road of half width `half_width`.
bool FootprintClear(const Asset& asset, const Eigen::Matrix3d& r, const Eigen::Vector3d& p,
                    double half_width, double clearance_m, const std::vector<CenterlineSample>& c) {
  const Eigen::Vector2f lo = asset.footprint_lo, hi = asset.footprint_hi;
  if (lo.x() > hi.x()) return true;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), 0.0);
    if (DistanceToRoad(p + r * corner, c) < half_width + clearance_m) return false;
  }
  return true;
}

// Interpolated centreline sample at arc length s.
CenterlineSample SampleAt(const std::vector<CenterlineSample>& c, double s) {
  auto it = std::lower_bound(c.begin(), c.end(), s,
                             [](const CenterlineSample& a, double v) { return a.s_m < v; });
  if (it == c.begin()) return c.front();
  if (it == c.end()) return c.back();
  const CenterlineSample& b = *it;
  const CenterlineSample& a = *(it - 1);
  const double t = (s - a.s_m) / std::max(1e-9, b.s_m - a.s_m);
  CenterlineSample r;
  r.s_m = s;
  r.position = a.position + t * (b.position - a.position);
  r.tangent = (a.tangent + t * (b.tangent - a.tangent)).normalized();
  return r;
}

// Adds one level of an asset instance. Its materials are those of `owner` (level 0: the levels
// of an asset share materials, so they add no draw calls).
bool SameMaterial(const Material& a, const Material& b) {
  return a.texture == b.texture && a.base_color == b.base_color && a.emissive == b.emissive &&
         a.specular == b.specular && a.uv_scale == b.uv_scale && a.snow_cover == b.snow_cover &&
         a.wet_response == b.wet_response && a.double_sided == b.double_sided &&
         a.alpha_test == b.alpha_test && a.draw_order == b.draw_order;
}

// The scene's index of each material of `asset`: a texture file is loaded once and equal
// materials of different assets (walls, roofs, panes, metal, tyres, ...) are one material, so
// that they are drawn together.
std::vector<int> SceneMaterials(const Asset& asset, SceneGeometry& out) {
  std::vector<int> index;
  for (Material m : asset.geometry.materials) {
    if (m.texture >= 0) {
      const Texture& t = asset.geometry.textures[m.texture];
      int found = -1;
      for (size_t i = 0; i < out.textures.size() && found < 0; ++i) {
        if (out.textures[i].name == t.name) found = static_cast<int>(i);
      }
      if (found < 0) {
        out.textures.push_back(t);
        found = static_cast<int>(out.textures.size()) - 1;
      }
      m.texture = found;
    }
    int same = -1;
    for (size_t i = 0; i < out.materials.size() && same < 0; ++i) {
      if (SameMaterial(out.materials[i], m)) same = static_cast<int>(i);
    }
    if (same < 0) {
      out.materials.push_back(m);
      same = static_cast<int>(out.materials.size()) - 1;
    }
    index.push_back(same);
  }
  return index;
}

void AddLevel(const Asset& asset, const Asset& owner, const Eigen::Matrix3f& r,
              const Eigen::Vector3f& t, SceneGeometry& out,
              std::map<const Asset*, std::vector<int>>& materials, int lod_group, int lod_level,
              int lod_count) {
  auto it = materials.find(&owner);
  if (it == materials.end()) it = materials.emplace(&owner, SceneMaterials(owner, out)).first;
  for (const Mesh& src : asset.geometry.meshes) {
    Mesh m = src;
    m.material = it->second.at(static_cast<size_t>(m.material));
    for (auto& p : m.positions) p = r * p + t;
    for (auto& n : m.normals) n = r * n;
    m.lod_group = lod_group;
    m.lod_level = lod_level;
    m.lod_count = lod_count;
    out.meshes.push_back(std::move(m));
  }
}

// The levels of detail of one asset; an asset with several gets an LOD group per instance.
struct AssetLevels {
  std::vector<Asset> levels;
  std::vector<int> counts;  // levels served by each (repeated files are loaded once)
};

void AddInstance(const AssetLevels& asset, const Eigen::Matrix3f& r, const Eigen::Vector3f& t,
                 SceneGeometry& out, std::map<const Asset*, std::vector<int>>& material_base,
                 int* next_group) {
  if (asset.levels.size() == 1) {
    AddLevel(asset.levels[0], asset.levels[0], r, t, out, material_base, -1, 0, 1);
    return;
  }
  const int group = (*next_group)++;
  for (size_t l = 0, first = 0; l < asset.levels.size(); first += asset.counts[l], ++l) {
    AddLevel(asset.levels[l], asset.levels[0], r, t, out, material_base, group,
             static_cast<int>(first), asset.counts[l]);
  }
}

}  // namespace

void AppendGeometry(const SceneGeometry& src, SceneGeometry& dst) {
  int group_base = 0;
  for (const Mesh& m : dst.meshes) group_base = std::max(group_base, m.lod_group + 1);
  if (dst.lod_distance_m.empty()) dst.lod_distance_m = src.lod_distance_m;
  const int tex_base = static_cast<int>(dst.textures.size());
  const int mat_base = static_cast<int>(dst.materials.size());
  dst.textures.insert(dst.textures.end(), src.textures.begin(), src.textures.end());
  for (Material m : src.materials) {
    if (m.texture >= 0) m.texture += tex_base;
    dst.materials.push_back(m);
  }
  for (Mesh m : src.meshes) {
    m.material += mat_base;
    if (m.lod_group >= 0) m.lod_group += group_base;
    dst.meshes.push_back(std::move(m));
  }
}

PlacedScene LoadAndPlaceScene(const fs::path& scene_dir, const RoadGeometry& road,
                              const Appearance& appearance, uint64_t seed) {
  return LoadAndPlaceScene(
      scene_dir, [&road]() -> const RoadGeometry& { return road; }, appearance, seed);
}

PlacedScene LoadAndPlaceScene(const fs::path& scene_dir,
                              const std::function<const RoadGeometry&()>& get_road,
                              const Appearance& appearance, uint64_t seed) {
  Require(fs::is_directory(scene_dir), "scene folder not found: '" + scene_dir.string() + "'");
  const SceneDescription desc = ParseSceneDescription(scene_dir / "scene.yaml");
  // Every mesh file (a level repeated in the next is loaded once), read by two threads: the
  // asset files alternate between them (assimp importers are per thread).
  std::vector<std::string> to_load;
  for (const auto& [name, files] : desc.assets) {
    for (size_t l = 0; l < files.size(); ++l) {
      if (l == 0 || files[l] != files[l - 1]) to_load.push_back(files[l]);
    }
  }
  std::vector<Asset> loaded(to_load.size());
  std::vector<std::exception_ptr> errors(to_load.size());
  const auto load_every_other = [&](size_t first) {
    TextureCache cache;
    for (size_t i = first; i < to_load.size(); i += 2) {
      try {
        loaded[i] = LoadAsset(scene_dir / to_load[i], appearance, cache);
      } catch (...) {
        errors[i] = std::current_exception();
        return;
      }
    }
  };
  std::future<void> odd = std::async(std::launch::async, load_every_other, size_t{1});
  load_every_other(0);  // catches, as does the other thread
  odd.get();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);  // the first file in order that failed, as one thread
  }
  std::map<std::string, AssetLevels> assets;
  size_t next_loaded = 0;
  for (const auto& [name, files] : desc.assets) {
    AssetLevels& a = assets[name];
    for (size_t l = 0; l < files.size(); ++l) {
      if (l > 0 && files[l] == files[l - 1]) {
        ++a.counts.back();
        continue;
      }
      a.levels.push_back(std::move(loaded[next_loaded++]));
      a.counts.push_back(1);
      const auto& m0 = a.levels.front().geometry.materials;
      const auto& ml = a.levels.back().geometry.materials;
      bool same = m0.size() == ml.size();
      for (size_t i = 0; same && i < m0.size(); ++i) {
        same = (m0[i].texture < 0) == (ml[i].texture < 0) && m0[i].base_color == ml[i].base_color &&
               m0[i].emissive == ml[i].emissive;
      }
      Require(same, (scene_dir / files[l]).string() +
                        ": a level of detail must have the materials of '" + files[0] +
                        "', in the same order");
    }
    a.counts.back() = kMaxLodLevels;  // the last level serves every further one
  }
  int next_group = 0;
  PlacedScene out;
  const RoadGeometry& road = get_road();
  if (road.centerline.size() < 2) return out;
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 99);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::map<const Asset*, std::vector<int>> material_base;
  const double length = road.centerline.back().s_m;
  const double half_width = road.road_width_m / 2;
  for (const SceneRow& row : desc.rows) {
    for (int side_i = 0; side_i < 2; ++side_i) {
      const double side = side_i == 0 ? 1.0 : -1.0;  // +1 = left of the direction of travel
      if ((row.side == "left" && side < 0) || (row.side == "right" && side > 0)) continue;
      for (double s = row.start_m + uni(rng) * row.spacing_m; s < length; s += row.spacing_m) {
        const double pick = uni(rng), along = (uni(rng) - 0.5) * 2 * row.jitter_m;
        const double across = (uni(rng) - 0.5) * 2 * row.offset_jitter_m;
        const double yaw = (uni(rng) - 0.5) * 2 * row.yaw_jitter_deg * M_PI / 180;
        const size_t which = std::min(row.assets.size() - 1, size_t(uni(rng) * row.assets.size()));
        if (pick > row.probability) continue;
        const CenterlineSample c = SampleAt(road.centerline, std::clamp(s + along, 0.0, length));
        const Eigen::Vector3d left(-c.tangent.y(), c.tangent.x(), 0.0);
        const double offset = half_width + row.offset_m + across;
        const Eigen::Vector3d p = c.position + side * offset * left;
        // Skip where a curve brings another part of the road too close.
        if (DistanceToRoad(p, road.centerline) < offset - 0.3) continue;
        const Eigen::Vector3d front = (row.face_road ? -side : side) * left;  // asset +y
        const Eigen::Vector3d z(0, 0, 1);
        const Eigen::Vector3d x = front.cross(z);
        Eigen::Matrix3d r;
        r << x, front, z;
        r = r * Eigen::AngleAxisd(yaw, z).toRotationMatrix();
        const AssetLevels& asset = assets.at(row.assets[which]);
        if (desc.clearance_m >= 0 && !FootprintClear(asset.levels.front(), r, p, half_width,
                                                     desc.clearance_m, road.centerline)) {
          continue;
        }
        AddInstance(asset, r.cast<float>(), p.cast<float>(), out.geometry, material_base,
                    &next_group);
      }
    }
  }
  if (desc.lamps.enabled) {
    const SceneLamps& l = desc.lamps;
    int k = 0;
    for (double s = l.spacing_m / 2; s < length; s += l.spacing_m, ++k) {
      const double side = (k % 2 == 0) ? 1.0 : -1.0;
      const CenterlineSample c = SampleAt(road.centerline, s);
      const Eigen::Vector3d left(-c.tangent.y(), c.tangent.x(), 0.0);
      const double offset = half_width + l.offset_m;
      const Eigen::Vector3d p = c.position + side * offset * left;
      if (DistanceToRoad(p, road.centerline) < offset - 0.3) continue;
      if (!l.asset.empty()) {
        const Eigen::Vector3d front = -side * left, z(0, 0, 1);
        Eigen::Matrix3d r;
        r << front.cross(z), front, z;
        AddInstance(assets.at(l.asset), r.cast<float>(), p.cast<float>(), out.geometry,
                    material_base, &next_group);
      }
      PointLight light;
      light.position =
          (p - side * l.head_out_m * left + Eigen::Vector3d(0, 0, l.height_m - 0.3)).cast<float>();
      light.color = l.color;
      light.range_m = static_cast<float>(l.range_m);
      out.lamps.push_back(light);
    }
  }
  spdlog::debug("render: scene '{}' placed {} meshes, {} lamps", scene_dir.string(),
                out.geometry.meshes.size(), out.lamps.size());
  return out;
}

}  // namespace abslam::sim
