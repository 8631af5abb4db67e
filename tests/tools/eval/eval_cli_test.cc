// `abslam eval` end to end: exit codes, messages, JSON contract and the PNG.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("eval_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Runs abslam eval with the arguments; returns the exit code, stdout and stderr in out_/err_.
  int Run(const std::string& args) {
    const std::string cmd = std::string(ABSLAM_BINARY_DIR) + "/abslam eval " + args + " >" +
                            (dir_ / "out.txt").string() + " 2>" + (dir_ / "err.txt").string();
    const int status = std::system(cmd.c_str());
    out_ = Read(dir_ / "out.txt");
    err_ = Read(dir_ / "err.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string Read(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  // A curved 3D path, 100 poses at 10 Hz; the estimate is the GT at 1/3 scale, rotated, with a
  // known lateral error on every 10th pose, and poses 40..44 missing.
  void MakePair() {
    std::ostringstream gt, est;
    gt.precision(17);
    est.precision(17);
    gt << "# ground truth\n";
    for (int i = 0; i < 100; ++i) {
      const double t = 0.1 * i, x = 2.0 * i * 0.1, y = std::sin(0.3 * i), z = 0.05 * std::cos(i);
      gt << t << " " << x << " " << y << " " << z << " 0 0 0 1\n";
      if (i >= 40 && i < 45) continue;
      const double e = i % 10 == 0 ? 0.3 : 0.0;
      // est = (1/3) * Rz(90) * (p + e*z-axis)
      est << t << "," << -(y) / 3.0 << "," << x / 3.0 << "," << (z + e) / 3.0
          << ",0,0,0.7071067811865476,0.7071067811865476\n";
    }
    gt_ = Write("gt.txt", gt.str());
    est_ = Write("est.txt", est.str());
  }
  fs::path dir_, gt_, est_;
  std::string out_, err_;
};

TEST_F(EvalCli, GoodInputWritesJsonAndPlot) {
  MakePair();
  const fs::path json = dir_ / "r.json", png = dir_ / "r.png";
  ASSERT_EQ(Run(gt_.string() + " " + est_.string() + " --json " + json.string() + " --plot " +
                png.string()),
            0)
      << err_;
  EXPECT_NE(out_.find("ATE [m]"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(Read(json));
  EXPECT_EQ(j["n_gt"], 100);
  EXPECT_EQ(j["n_est"], 95);
  EXPECT_EQ(j["n_pairs"], 95);
  EXPECT_DOUBLE_EQ(j["completion"].get<double>(), 0.95);
  EXPECT_EQ(j["align"], "sim3");
  EXPECT_NEAR(j["scale"].get<double>(), 3.0, 0.05);
  EXPECT_GT(j["ate"]["rmse"].get<double>(), 0.01);
  EXPECT_LT(j["ate"]["rmse"].get<double>(), 0.3);
  EXPECT_EQ(j["n_frames"], 100);  // no frames given: the GT poses stand for them
  EXPECT_EQ(j.size(), 12u);
  // PNG: the requested size, and not blank.
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 1500);
  EXPECT_EQ(cairo_image_surface_get_height(s), 650);
  cairo_surface_destroy(s);
  // Exact copy with no alignment: zero errors.
  ASSERT_EQ(Run(gt_.string() + " " + gt_.string() + " --align none --json " + json.string()), 0);
  const nlohmann::json z = nlohmann::json::parse(Read(json));
  EXPECT_EQ(z["ate"]["max"].get<double>(), 0.0);
  EXPECT_EQ(z["rpe_trans"]["max"].get<double>(), 0.0);
  EXPECT_EQ(z["scale"].get<double>(), 1.0);
  // Metre-based RPE.
  ASSERT_EQ(Run(gt_.string() + " " + est_.string() + " --delta 2 --delta-unit m"), 0) << err_;
}

TEST_F(EvalCli, FramesFileCountsCompletionAgainstTheFrames) {
  MakePair();
  // 50 frames at 5 Hz over 0 .. 9.8 s; the estimate lacks 4.0 .. 4.4 s, so 3 of them are lost.
  std::ostringstream frames;
  frames << "# timestamp\n";
  for (int k = 0; k < 50; ++k) frames << 0.2 * k << "\n";
  const fs::path list = Write("times.txt", frames.str()), json = dir_ / "f.json";
  ASSERT_EQ(Run(gt_.string() + " " + est_.string() + " --frames " + list.string() + " --json " +
                json.string()),
            0)
      << err_;
  const nlohmann::json j = nlohmann::json::parse(Read(json));
  EXPECT_EQ(j["n_frames"], 50);
  EXPECT_DOUBLE_EQ(j["completion"].get<double>(), 47.0 / 50.0);
  EXPECT_NE(out_.find("tracked 47 of 50 frames"), std::string::npos) << out_;
  // Bad frame lists and both flags at once are bad input.
  const fs::path bad = Write("bad_times.txt", "0.0\nzero\n");
  EXPECT_EQ(Run(gt_.string() + " " + est_.string() + " --frames " + bad.string()), 2);
  EXPECT_NE(err_.find("bad_times.txt:2"), std::string::npos) << err_;
  EXPECT_EQ(Run(gt_.string() + " " + est_.string() + " --frames " + list.string() + " --sequence " +
                dir_.string()),
            2);
}

TEST_F(EvalCli, DenseGroundTruthWithoutFramesWarns) {
  MakePair();
  std::ostringstream sparse;
  std::istringstream in(Read(est_));
  int n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    if (n % 3 == 0) sparse << line << "\n";  // an estimate at a third of the GT's rate
  }
  const fs::path est = Write("sparse.txt", sparse.str());
  ASSERT_EQ(Run(gt_.string() + " " + est.string()), 0) << err_;
  const std::string warned = out_ + err_;  // the logger's warning, on whichever stream it uses
  EXPECT_NE(warned.find("--sequence DIR or --frames FILE"), std::string::npos) << warned;
  ASSERT_EQ(Run(gt_.string() + " " + est_.string()), 0) << err_;
  EXPECT_EQ((out_ + err_).find("--sequence"), std::string::npos) << out_ << err_;
}

TEST_F(EvalCli, MissingFileNamesIt) {
  MakePair();
  EXPECT_EQ(Run(gt_.string() + " " + (dir_ / "nope.txt").string()), 2);
  EXPECT_NE(err_.find("nope.txt"), std::string::npos) << err_;
}

TEST_F(EvalCli, EmptyFileIsExit2) {
  MakePair();
  const fs::path empty = Write("empty.txt", "# nothing here\n");
  EXPECT_EQ(Run(gt_.string() + " " + empty.string()), 2);
  EXPECT_NE(err_.find("empty.txt: no poses"), std::string::npos) << err_;
}

TEST_F(EvalCli, NoOverlapIsExit2) {
  MakePair();
  const fs::path late =
      Write("late.txt", "500 0 0 0 0 0 0 1\n501 1 0 0 0 0 0 1\n502 1 1 0 0 0 0 1\n");
  EXPECT_EQ(Run(gt_.string() + " " + late.string()), 2);
  EXPECT_NE(err_.find("no overlapping timestamps"), std::string::npos) << err_;
}

TEST_F(EvalCli, FewerThanThreePairsIsExit2) {
  MakePair();
  const fs::path two = Write("two.txt", "0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n");
  EXPECT_EQ(Run(gt_.string() + " " + two.string()), 2);
  EXPECT_NE(err_.find("only 2 matched"), std::string::npos) << err_;
  EXPECT_NE(err_.find("at least 3"), std::string::npos) << err_;
}

TEST_F(EvalCli, MalformedLineIsExit2WithLineNumber) {
  MakePair();
  const fs::path bad = Write("bad.txt", "# c\n0 0 0 0 0 0 0 1\n0.1 1 0 nan 0 0 0 1\n");
  EXPECT_EQ(Run(gt_.string() + " " + bad.string()), 2);
  EXPECT_NE(err_.find("bad.txt:3:"), std::string::npos) << err_;
}

TEST_F(EvalCli, BadFlagsAreExit2) {
  MakePair();
  const std::string files = gt_.string() + " " + est_.string();
  EXPECT_EQ(Run(files + " --align sim2"), 2);
  EXPECT_NE(err_.find("--align"), std::string::npos) << err_;
  EXPECT_EQ(Run(files + " --delta-unit s"), 2);
  EXPECT_NE(err_.find("--delta-unit"), std::string::npos) << err_;
  EXPECT_EQ(Run(files + " --delta 0.5"), 2);
  EXPECT_EQ(Run(files + " --max-diff -1"), 2);
  EXPECT_EQ(Run(gt_.string()), 2);  // estimate missing
  EXPECT_EQ(Run("--help"), 0);
}

}  // namespace
