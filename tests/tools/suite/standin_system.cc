// A stand-in SLAM system for the plug-in tests: reads a TUM ground truth and writes it back
// through a known Sim(3) (scale 0.5, 30 degrees about z, offset 1 2 3) with Gaussian position
// noise from --seed, in a chosen format, then behaves as told.
//   standin_system --gt FILE --out FILE [--format tum|tum_ns|euroc_csv|kitti] [--noise M]
//       [--seed N] [--also-tum FILE] [--args FILE] [--pid-file FILE]
//       [--behave ok|crash_after|crash_before|hang|no_output|fork_hang|fail_after]
// --also-tum writes the same poses as a TUM file in seconds (what `abslam eval` reads);
// --args writes argv, one element per line; fork_hang forks a child that writes its pid to
// --pid-file, then both sleep.
#include <unistd.h>

#include <Eigen/Geometry>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Pose {
  double t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::vector<Pose> ReadTum(const std::string& path) {
  std::ifstream in(path);
  std::vector<Pose> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Pose pose;
    double qx, qy, qz, qw;
    if (ss >> pose.t >> pose.p.x() >> pose.p.y() >> pose.p.z() >> qx >> qy >> qz >> qw) {
      pose.q = Eigen::Quaterniond(qw, qx, qy, qz).normalized();
      out.push_back(pose);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string gt, out, format = "tum", behave = "ok", also_tum, args_file, pid_file;
  double noise = 0.01;
  unsigned seed = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--gt")
      gt = v;
    else if (k == "--out")
      out = v;
    else if (k == "--format")
      format = v;
    else if (k == "--behave")
      behave = v;
    else if (k == "--noise")
      noise = std::atof(v.c_str());
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--also-tum")
      also_tum = v;
    else if (k == "--args")
      args_file = v;
    else if (k == "--pid-file")
      pid_file = v;
    else {
      std::fprintf(stderr, "standin: unknown option %s\n", k.c_str());
      return 3;
    }
  }
  if (!args_file.empty()) {
    std::ofstream a(args_file);
    for (int i = 0; i < argc; ++i) a << argv[i] << "\n";
  }
  std::printf("standin: %s -> %s (%s, seed %u)\n", gt.c_str(), out.c_str(), format.c_str(), seed);
  std::fflush(stdout);
  if (behave == "crash_before") std::abort();
  if (behave == "hang") {
    for (;;) ::pause();
  }
  if (behave == "fork_hang") {
    const pid_t child = ::fork();
    if (child == 0) {
      std::ofstream(pid_file) << ::getpid() << "\n";
      for (;;) ::pause();
    }
    for (;;) ::pause();
  }
  if (behave == "no_output") return 0;
  const std::vector<Pose> poses = ReadTum(gt);
  const double s = 0.5;
  const Eigen::Quaterniond r(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d offset(1, 2, 3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::FILE* f = std::fopen(out.c_str(), "w");
  std::FILE* tum = also_tum.empty() ? nullptr : std::fopen(also_tum.c_str(), "w");
  if (!f) return 4;
  if (format == "euroc_csv") std::fprintf(f, "timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n");
  for (const Pose& pose : poses) {
    const Eigen::Vector3d n(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d p = s * (r * pose.p) + offset + n;
    const Eigen::Quaterniond q = (r * pose.q).normalized();
    const long long ns = std::llround(pose.t * 1e9);
    if (format == "tum") {
      std::fprintf(f, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", pose.t, p.x(), p.y(), p.z(),
                   q.x(), q.y(), q.z(), q.w());
    } else if (format == "tum_ns") {
      std::fprintf(f, "%lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", ns, p.x(), p.y(), p.z(), q.x(),
                   q.y(), q.z(), q.w());
    } else if (format == "euroc_csv") {
      std::fprintf(f, "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ns, p.x(), p.y(), p.z(), q.w(),
                   q.x(), q.y(), q.z());
    } else {
      const Eigen::Matrix3d m = q.toRotationMatrix();
      for (int y = 0; y < 3; ++y) {
        std::fprintf(f, "%.12f %.12f %.12f %.9f%s", m(y, 0), m(y, 1), m(y, 2), p(y),
                     y < 2 ? " " : "\n");
      }
    }
    if (tum) {
      std::fprintf(tum, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", pose.t, p.x(), p.y(), p.z(),
                   q.x(), q.y(), q.z(), q.w());
    }
  }
  std::fclose(f);
  if (tum) std::fclose(tum);
  if (behave == "crash_after") std::abort();
  if (behave == "fail_after") return 1;
  return 0;
}
