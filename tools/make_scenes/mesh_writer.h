// Small mesh builder for the scene assets, written as Wavefront OBJ + MTL. Asset frame: z up,
// +y = front (faces the road), x along the road, metres. OBJ texture v = 1 is the image top.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace abslam::make_scenes {

struct ObjMaterial {
  std::string name;             // conventions read by the loader: window, lamp, roof, glass...
  std::string texture;          // PNG file name next to the OBJ, or empty
  Eigen::Vector3f kd{1, 1, 1};  // linear, multiplies the texture
  Eigen::Vector3f ke{0, 0, 0};  // emissive
};

class MeshWriter {
 public:
  int AddMaterial(const ObjMaterial& m);
  // Quad p0..p3 counter-clockwise seen from the front; uv per corner.
  void Quad(int material, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
            const Eigen::Vector3f& p2, const Eigen::Vector3f& p3, Eigen::Vector2f uv0,
            Eigen::Vector2f uv1, Eigen::Vector2f uv2, Eigen::Vector2f uv3);
  // Axis-aligned box; texture repeats every tile_m metres on every face (0 = one copy per face).
  // With the bottom the box is closed and the renderer culls its back faces. Faces are wound
  // inwards (normals too); the renderer re-orients closed surfaces and lights both sides.
  void Box(int material, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float tile_m = 1.f,
           bool bottom = false);
  // Vertical (axis z) or horizontal (axis x or y) cylinder without caps.
  void Cylinder(int material, const Eigen::Vector3f& base, char axis, float radius, float length,
                int sides, float tile_m = 1.f);
  // Flat disc facing along the axis (y or x), e.g. a wheel side.
  void Disc(int material, const Eigen::Vector3f& centre, char axis, float radius, int sides);
  // Icosphere (1 subdivision, 80 triangles; 0: the icosahedron, 20) scaled per axis, uv from
  // spherical angles. The 12 icosahedron corners get the same jitter at either subdivision.
  void Blob(int material, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii, float jitter,
            unsigned seed, int subdivisions = 1);
  int triangles() const { return static_cast<int>(faces_.size()); }
  // Writes <dir>/<name>.obj and <dir>/<name>.mtl.
  void Write(const std::filesystem::path& dir, const std::string& name) const;

 private:
  struct Face {
    int material;
    int v[3], t[3], n[3];
  };
  int Vertex(const Eigen::Vector3f& p);
  int Uv(const Eigen::Vector2f& t);
  int Normal(const Eigen::Vector3f& n);
  void Triangle(int material, const Eigen::Vector3f* p, const Eigen::Vector2f* t,
                const Eigen::Vector3f* n);
  std::vector<ObjMaterial> materials_;
  std::vector<Eigen::Vector3f> v_, n_;
  std::vector<Eigen::Vector2f> t_;
  std::vector<Face> faces_;
};

}  // namespace abslam::make_scenes
