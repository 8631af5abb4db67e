# sim_geometry: the mesh types shared by the road (which builds them) and the renderer (which
# draws them). Headers only.
abslam_module(NAME sim_geometry DEPS Eigen3::Eigen)
