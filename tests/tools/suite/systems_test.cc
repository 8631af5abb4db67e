// SLAM systems as plug-ins of the suite: system files (strict keys, placeholders, ${VAR}), the
// process runner (timeout of a forking system, log cap), output normalisation (ns TUM, EuRoC csv
// with wxyz, KITTI poses, time_unit auto), outcomes, aggregation, and whole suites with the
// stand-in system (standin_system.cc) whose ATE must match `abslam eval` on the same poses.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tests/common/real_data.h"
#include "tests/tools/suite/test_support.h"
#include "tools/suite/aggregate.h"
#include "tools/suite/process.h"
#include "tools/suite/record.h"
#include "tools/suite/suite.h"
#include "tools/suite/system.h"
#include "tools/suite/system_inputs.h"
#include "tools/suite/system_output.h"

namespace abslam::suite {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kFake = std::string(ABSLAM_SOURCE_DIR) + "/tests/tools/suite/fake_abslam.sh";

fs::path TempRoot(const std::string& tag) {
  return testing_support::TempRoot("abslam-systems", tag);
}
using testing_support::ErrorOf;

const char* kGood = R"(name: standin
description: the test stand-in
argv: ["/bin/true", "{seq_dir}/groundtruth.txt", "--out={out_dir}/traj.txt"]
env: {DISPLAY: ""}
output: {path: "traj*.txt", format: tum, time_unit: auto, quaternion: xyzw, poses: frames}
timeout_s: 30
repeats: 3
deterministic: false
)";

TEST(SystemFile, StrictKeysAndValuesNameTheFileAndKey) {
  const SystemSpec s = ParseSystemFile(kGood, "sys.yaml");
  EXPECT_EQ(s.name, "standin");
  EXPECT_EQ(s.Runs(), 3);
  EXPECT_EQ(s.Label(), "standin (the test stand-in)");
  EXPECT_EQ(s.env.at("DISPLAY"), "");
  EXPECT_NO_THROW(ValidateSystem(s));
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kGood;
    t.replace(t.find(from), from.size(), to);
    return ErrorOf([&] { ParseSystemFile(t, "sys.yaml"); });
  };
  EXPECT_NE(with("timeout_s", "timeout").find("sys.yaml: timeout: unknown key"), std::string::npos);
  EXPECT_NE(with("argv:", "arg:").find("sys.yaml: arg: unknown key"), std::string::npos);
  EXPECT_NE(with("path: \"traj*.txt\", ", "").find("sys.yaml: output.path: required key missing"),
            std::string::npos);
  EXPECT_NE(with("format: tum", "format: csv").find("output.format: 'csv' is not one of"),
            std::string::npos);
  EXPECT_NE(with("time_unit: auto", "time_unit: min").find("output.time_unit"), std::string::npos);
  EXPECT_NE(with("repeats: 3", "repeats: 0").find("repeats"), std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParseSystemFile("name: x\noutput: {path: t}\n", "f.yaml");
            }).find("f.yaml: argv: required key missing"),
            std::string::npos);
  EXPECT_EQ(ParseSystemFile(std::string(kGood) + "output: x\n", "d.yaml").name, "standin")
      << "yaml-cpp keeps the first of duplicate keys";
  // deterministic: one run.
  EXPECT_EQ(ParseSystemFile(std::string(kGood).replace(std::string(kGood).find("false"), 5, "true"),
                            "s.yaml")
                .Runs(),
            1);
  EXPECT_EQ(BuiltinSystem("orb")->Label(), "abslam orb (ORB-SLAM3-style)");
  EXPECT_EQ(BuiltinSystem("ab")->Label(), "abslam ab");
}

TEST(SystemFile, ProgramMustExistAndBeExecutable) {
  const fs::path root = TempRoot("prog");
  std::ofstream(root / "notexec") << "#!/bin/sh\n";
  ::chmod((root / "notexec").c_str(), 0644);
  auto prog = [&](const std::string& p) {
    SystemSpec s = ParseSystemFile(kGood, root / "sys.yaml");
    s.argv[0] = p;
    return ErrorOf([&] { ValidateSystem(s); });
  };
  EXPECT_NE(prog((root / "missing").string()).find("sys.yaml: argv[0]"), std::string::npos);
  EXPECT_NE(prog((root / "missing").string()).find("no such program"), std::string::npos);
  EXPECT_NE(prog((root / "notexec").string()).find("is not executable"), std::string::npos);
  EXPECT_EQ(prog("true"), "(no error)");  // found on PATH
  EXPECT_NE(prog("{seq_dir}/bin").find("no {placeholder}"), std::string::npos);
  fs::remove_all(root);
}

TEST(Placeholders, FillPartsOfOneElementAndNeverSplit) {
  const SystemSpec s = ParseSystemFile(kGood, "sys.yaml");
  const PlaceholderValues v = {{"seq_dir", "/data/my seq; rm -rf ~"}, {"out_dir", "/o"}};
  const std::map<std::string, std::string> env = {{"ORB", "/opt/orb slam"}};
  EXPECT_EQ(ExpandElement("--gt={seq_dir}/gt.txt", &v, &env, s, "argv[1]"),
            "--gt=/data/my seq; rm -rf ~/gt.txt");
  EXPECT_EQ(ExpandElement("${ORB}/Vocabulary/{out_dir}", &v, &env, s, "argv[1]"),
            "/opt/orb slam/Vocabulary//o");
  const std::vector<std::string> argv = ExpandArgv(s, v);
  ASSERT_EQ(argv.size(), 3u);
  EXPECT_EQ(argv[1], "/data/my seq; rm -rf ~/groundtruth.txt");
  EXPECT_NE(ErrorOf([&] {
              ExpandElement("${NOPE_UNSET_VAR}/x", &v, &env, s, "argv[0]");
            }).find("sys.yaml: argv[0]: environment variable NOPE_UNSET_VAR is not set"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ExpandElement("{bogus}", &v, &env, s, "argv[2]");
            }).find("sys.yaml: argv[2]: unknown placeholder {bogus}"),
            std::string::npos);
  const PlaceholderValues bad = {{"seq_dir", "a\nb"}};
  EXPECT_NE(
      ErrorOf([&] { ExpandElement("{seq_dir}", &bad, &env, s, "argv[1]"); }).find("newline or NUL"),
      std::string::npos);
  const PlaceholderValues nul = {{"seq_dir", std::string("a\0b", 3)}};
  EXPECT_NE(
      ErrorOf([&] { ExpandElement("{seq_dir}", &nul, &env, s, "argv[1]"); }).find("newline or NUL"),
      std::string::npos);
}

TEST(SystemOutput, TimeUnitsQuaternionOrderAndKittiRows) {
  const fs::path root = TempRoot("out");
  const std::vector<double> frames = {0.0, 0.5, 1.0, 1.5};
  const std::pair<double, double> gt = {0.0, 1.5};
  SystemOutput out;
  WriteFileAtomic(root / "ns.txt",
                  "500000000 1 2 3 0 0 0 1\n0 0 0 0 0 0 0 1\n1500000000 2 2 2 0 0 0 2\n");
  NormalizedTrajectory t = ReadSystemOutput(root / "ns.txt", out, frames, gt);
  EXPECT_EQ(t.time_unit, "ns");
  ASSERT_EQ(t.timestamps_s.size(), 3u);
  EXPECT_DOUBLE_EQ(t.timestamps_s[1], 0.5);                 // sorted
  EXPECT_DOUBLE_EQ(t.world_from_cam[2].rotation.w(), 1.0);  // normalised
  // EuRoC csv with a header line and w first: a half turn about x.
  out.format = OutputFormat::kEurocCsv;
  out.wxyz = true;
  WriteFileAtomic(root / "e.csv",
                  "timestamp,px,py,pz,qw,qx,qy,qz\n0,1,2,3,0,1,0,0\n"
                  "1000,1,2,3,0,1,0,0\n");
  t = ReadSystemOutput(root / "e.csv", out, frames, {0.0, 1e-6});
  EXPECT_NEAR(std::abs(t.world_from_cam[0].rotation.x()), 1.0, 1e-12);
  // KITTI: one row per frame, matched by index.
  out = SystemOutput{};
  out.format = OutputFormat::kKittiPoses;
  std::string rows;
  for (int i = 0; i < 4; ++i) rows += "1 0 0 " + std::to_string(i) + " 0 1 0 0 0 0 1 0\n";
  WriteFileAtomic(root / "k.txt", rows);
  t = ReadSystemOutput(root / "k.txt", out, frames, gt);
  EXPECT_DOUBLE_EQ(t.timestamps_s[3], 1.5);
  EXPECT_DOUBLE_EQ(t.world_from_cam[3].translation.x(), 3.0);
  WriteFileAtomic(root / "k3.txt", rows.substr(0, rows.rfind("1 0 0 3")));
  try {
    ReadSystemOutput(root / "k3.txt", out, frames, gt);
    ADD_FAILURE() << "3 rows for 4 frames accepted";
  } catch (const BadOutput& e) {
    EXPECT_NE(std::string(e.what()).find("3 rows for a sequence of 4 frames"), std::string::npos);
  }
  // No unit overlaps: the message gives the observed range.
  try {
    PickTimeUnit(1e12, 2e12, gt, 0.5);  // 1000 s on in ns, and further in larger units
    ADD_FAILURE();
  } catch (const BadOutput& e) {
    EXPECT_NE(std::string(e.what()).find("1e+12 .. 2e+12"), std::string::npos) << e.what();
  }
  EXPECT_EQ(PickTimeUnit(0, 1500, gt, 0.5), TimeUnit::kMs);
  EXPECT_EQ(PickTimeUnit(250, 1.5e6, gt, 0.5), TimeUnit::kUs);
  EXPECT_EQ(FindOutput(root, "k*.txt"), root / "k.txt");
  EXPECT_EQ(FindOutput(root, "nothing*"), fs::path());
  fs::remove_all(root);
}

TEST(SystemInputs, DsoCameraAndOrbSlam3Settings) {
  PinholeCamera c;
  c.width = 640;
  c.height = 480;
  c.fx = 320;
  c.fy = 321;
  c.cx = 319.5;
  c.cy = 239.5;
  EXPECT_EQ(DsoCameraText(c),
            "Pinhole 320.000000000 321.000000000 319.500000000 239.500000000 0\n640 480\nnone\n"
            "640 480\n");
  c.dist = {0.1, -0.01, 0.001, 0.002, 0};
  EXPECT_EQ(DsoCameraText(c).rfind("RadTan 320.000000000 321.000000000 319.500000000 "
                                   "239.500000000 0.100000000 -0.010000000 0.001000000 0.002000000",
                                   0),
            0u);
  const std::string yaml = OrbSlam3SettingsText(c, 10.0);
  for (const char* key : {"File.version: \"1.0\"", "Camera1.fx: 320.000000000", "Camera1.k1: 0.1",
                          "Camera.width: 640", "Camera.fps: 10", "ORBextractor.nFeatures: 1000",
                          "Viewer.ViewpointF"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
  }
  EXPECT_NE(yaml.find("Camera.type: \"PinHole\""), std::string::npos);
  // A fisheye (equidistant) camera: ORB-SLAM3's KannalaBrandt8 keys and DSO's EquiDistant line.
  c.model = DistortionModel::kEquidistant;
  c.dist = {0.02, -0.01, 0.003, -0.001, 0};
  const std::string fisheye = OrbSlam3SettingsText(c, 10.0);
  for (const char* key :
       {"Camera.type: \"KannalaBrandt8\"", "Camera1.k1: 0.020000000", "Camera1.k4: -0.001000000"}) {
    EXPECT_NE(fisheye.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(fisheye.find("Camera1.p1"), std::string::npos);
  EXPECT_EQ(
      DsoCameraText(c).rfind("EquiDistant 320.000000000 321.000000000 319.500000000 "
                             "239.500000000 0.020000000 -0.010000000 0.003000000 -0.001000000",
                             0),
      0u);
}

// The typed record: a round trip keeps every key (also eval's nulls and keys the suite does not
// read), and a mistyped field names the file and the key path.
TEST(SuiteRecord, RoundTripAndTypeErrors) {
  const json j = json::parse(R"({"job_id": "s__ab", "job_index": 3, "scenario": "s", "mode": "ab",
    "system": "ab", "repeat": 0, "outcome": "ok", "completion": 1.0, "frames": 75,
    "ate": {"rmse": 0.1, "mean": 0.09, "median": 0.08, "std": 0.01, "min": 0.0, "max": 0.2},
    "rpe_rot_deg": {"rmse": null, "mean": null, "median": null, "std": null, "min": null,
                    "max": null},
    "ate_pct": null, "n_pairs": 75, "align": "sim3", "regression_reasons": ["a"]})");
  const SuiteRecord r = SuiteRecord::FromJson(j, "f.json: results[0]");
  EXPECT_EQ(*r.job_index, 3);
  EXPECT_DOUBLE_EQ(*r.ate->rmse, 0.1);
  EXPECT_FALSE(r.rpe_rot_deg->rmse.has_value());
  EXPECT_FALSE(r.ate_pct.has_value());
  EXPECT_EQ(r.rest.at("align"), "sim3");
  EXPECT_EQ(r.ToJson(), j);
  EXPECT_EQ(r.ToJson().dump(), j.dump()) << "75 stays an integer";
  auto error = [](const std::string& text) {
    return ErrorOf([&] { SuiteRecord::FromJson(json::parse(text), "f.json: results[2]"); });
  };
  EXPECT_NE(error(R"({"job_id": 3})").find("f.json: results[2].job_id: expected a string"),
            std::string::npos);
  EXPECT_NE(error(R"({"job_index": -1})").find("results[2].job_index: expected an integer"),
            std::string::npos);
  EXPECT_NE(error(R"({"ate": {"rmse": "x"}})").find("results[2].ate.rmse: expected a number"),
            std::string::npos);
  EXPECT_NE(error(R"({"regression_reasons": [1]})").find("regression_reasons[0]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ResultsFile::FromJson(json::parse(R"({"results": 5})"), "r.json");
            }).find("r.json: results: expected an array"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ResultsFile::FromJson(json::parse(R"({"results": [], "systems": [{"name": 1}]})"),
                                    "r.json");
            }).find("r.json: systems[0]"),
            std::string::npos);
}

// A KITTI folder (the real clip) as an input of external systems: ORB-SLAM3's ns times file, an
// EuRoC-shaped view of its images, settings from its calib.txt, and DSO's files.
TEST(SystemInputs, KittiFolderGetsTimesFileEurocViewSettingsAndDsoFiles) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path clip = testing_data::KittiClip();
  const fs::path root = TempRoot("kitti");
  const SequenceView view = ReadSequenceView(clip);
  ASSERT_EQ(view.timestamps_ns.size(), 160u);
  SystemSpec orb = ParseSystemFile(kGood, "sys.yaml");
  const PlaceholderValues v = PrepareRunInputs(orb, view, root / "orb", 7, 2);
  EXPECT_EQ(v.at("seed"), "7");
  EXPECT_EQ(v.at("repeat"), "2");
  std::ifstream times(v.at("times_file"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(times, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 160u);
  EXPECT_EQ(lines[1], "0000000000103875000");  // times.txt: 0.103875 s
  const fs::path image = fs::path(v.at("euroc_dir")) / "mav0/cam0/data" / (lines[1] + ".png");
  EXPECT_TRUE(fs::is_regular_file(image)) << image;  // a link to image_0/000001.png
  EXPECT_EQ(fs::canonical(image), fs::canonical(clip / "image_0" / "000001.png"));
  EXPECT_EQ(fs::path(v.at("images_dir")), fs::absolute(clip / "image_0").lexically_normal());
  const std::string calib = ReadFileToString(v.at("calib"));
  char fx[64];
  std::snprintf(fx, sizeof(fx), "Camera1.fx: %.9f", view.camera.fx);
  EXPECT_NE(calib.find(fx), std::string::npos);
  EXPECT_NE(calib.find("Camera.width: " + std::to_string(view.camera.width)), std::string::npos);
  EXPECT_NE(calib.find("ORBextractor.nFeatures: 2000"), std::string::npos);  // 1241 px wide
  SystemSpec dso = orb;
  dso.calibration = CalibrationFormat::kDso;
  const PlaceholderValues d = PrepareRunInputs(dso, view, root / "dso", 0, 0);
  EXPECT_EQ(fs::path(d.at("calib")).filename(), "camera.txt");
  EXPECT_EQ(ReadFileToString(d.at("calib")), DsoCameraText(view.camera));
  EXPECT_TRUE(fs::is_regular_file(fs::path(d.at("images_dir")) / "000159.png"));
  const std::string dso_times = ReadFileToString(root / "dso" / "dso" / "times.txt");
  EXPECT_EQ(dso_times.substr(0, 44), "000000 0.000000000\n000001 0.103875000\n000002");
  fs::remove_all(root);
}

Record MadeRun(const std::string& system, const std::string& outcome, double completion,
               double ate_pct, double ate_m, double rpe, double scale) {
  return {{"scenario", "s"},          {"mode", system},
          {"system", system},         {"outcome", outcome},
          {"completion", completion}, {"ate_pct", ate_pct},
          {"ate", {{"rmse", ate_m}}}, {"rpe_trans", {{"rmse", rpe}}},
          {"scale", scale},           {"job_id", system + std::to_string(ate_m)}};
}

TEST(Aggregation, ExactMediansAndSuccessRates) {
  const std::vector<Record> records = {
      MadeRun("x", "ok", 1.0, 1.0, 0.10, 0.01, 0.5),
      MadeRun("x", "ok_nonzero_exit", 0.95, 2.0, 0.30, 0.03, 0.7),  // counts: a valid trajectory
      MadeRun("x", "ok", 0.92, 2.5, 0.20, 0.02, 0.6),
      MadeRun("x", "ok", 1.0, 3.5, 0.40, 0.05, 0.9),       // ATE over 3 %: no success
      MadeRun("x", "ok", 0.85, 1.0, 0.05, 0.01, 0.5),      // completion under 0.9
      MadeRun("x", "timeout", 1.0, 1.0, 0.01, 0.01, 0.5),  // not ok
      MadeRun("y", "crash", 0.0, NAN, NAN, NAN, NAN),
      MadeRun("y", "no_output", 0.0, NAN, NAN, NAN, NAN)};
  const std::vector<Aggregate> a = AggregateRecords(records);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].runs, 6);
  EXPECT_EQ(a[0].successes, 3);
  EXPECT_DOUBLE_EQ(a[0].SuccessRate(), 0.5);
  EXPECT_DOUBLE_EQ(a[0].ate_m.median, 0.20);
  EXPECT_DOUBLE_EQ(a[0].ate_m.min, 0.10);
  EXPECT_DOUBLE_EQ(a[0].ate_m.max, 0.30);
  EXPECT_DOUBLE_EQ(a[0].completion.median, 0.95);
  EXPECT_DOUBLE_EQ(a[0].scale_median, 0.6);
  EXPECT_EQ(a[0].outcomes.at("ok"), 4);
  EXPECT_EQ(a[0].Cell(a[0].ate_m.median, 2), "0.20 (3/6)");
  EXPECT_EQ(a[1].successes, 0);
  EXPECT_EQ(a[1].Cell(0.1), "x");
  // Even count: the mean of the two middle values.
  const Spread s = SpreadOf({4, 1, 3, 2, NAN});
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  // Baseline: a drop in success rate and a figure beyond tolerance are reported apart.
  Baseline b;
  BaselineEntry e;
  e.scenario = "s";
  e.mode = "x";
  e.success_rate = 1.0;
  e.completion = 1.0;
  e.ate_pct = 1.0;
  e.rpe = 0.02;
  b.entries.push_back(e);
  Aggregate x = a[0];
  CompareAggregate(b, true, &x);
  ASSERT_EQ(x.success_reasons.size(), 1u);
  EXPECT_NE(x.success_reasons[0].find("success rate 3/6"), std::string::npos);
  ASSERT_EQ(x.figure_reasons.size(), 2u);  // ATE % 2.0 > 1.3 and completion 0.95 < 0.98
  x = a[0];
  CompareAggregate(b, false, &x);
  EXPECT_TRUE(x.figure_reasons.empty());
  EXPECT_EQ(x.success_reasons.size(), 1u);
}

TEST(Spawn, TimeoutKillsTheGroupOfAForkingSystemAndTheLogIsCapped) {
  const fs::path root = TempRoot("spawn");
  SpawnOptions o;
  o.cwd = root;
  o.log_path = root / "log.txt";
  o.timeout_s = 1.0;
  o.grace_s = 1.0;
  const SpawnResult r = SpawnSystem(
      {STANDIN_SYSTEM, "--behave", "fork_hang", "--pid-file", (root / "child.pid").string()}, o);
  EXPECT_TRUE(r.started);
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(r.term_signal, SIGTERM);
  std::ifstream pid_in(root / "child.pid");
  pid_t child = 0;
  ASSERT_TRUE(pid_in >> child) << "the forked child did not start";
  // No orphan: the child is gone, or a zombie waiting for init to reap it (state Z).
  auto running = [](pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const auto paren = line.rfind(')');
    return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
  };
  bool alive = true;
  for (int i = 0; i < 50 && alive; ++i) {
    alive = running(child);
    if (alive) ::usleep(20000);
  }
  EXPECT_FALSE(alive) << "child " << child << " outlived the timeout";
  // The cap: 4 kB kept of ~1 MB written, and the run still ends normally.
  SpawnOptions c;
  c.cwd = root;
  c.log_path = root / "big.txt";
  c.log_cap_bytes = 4096;
  const SpawnResult big = SpawnSystem({"/usr/bin/head", "-c", "1000000", "/dev/zero"}, c);
  EXPECT_TRUE(big.Ok());
  EXPECT_EQ(big.log_bytes, 4096u);
  EXPECT_EQ(big.log_dropped, 1000000u - 4096u);
  EXPECT_GT(big.peak_rss_kb, 0);
  EXPECT_LT(fs::file_size(root / "big.txt"), 4096u + 400u);
  // Working folder and environment.
  SpawnOptions e;
  e.cwd = root;
  e.log_path = root / "env.txt";
  e.env = {{"ABSLAM_TEST_VALUE", "a b; c"}};
  EXPECT_TRUE(SpawnSystem({"/usr/bin/env"}, e).Ok());
  EXPECT_NE(ReadFileToString(root / "env.txt").find("ABSLAM_TEST_VALUE=a b; c"), std::string::npos);
  const SpawnResult pwd = SpawnSystem({"/bin/pwd"}, e);
  EXPECT_TRUE(pwd.Ok());
  EXPECT_NE(ReadFileToString(root / "env.txt").find("\n" + fs::canonical(root).string() + "\n"),
            std::string::npos);
  fs::remove_all(root);
}

// Whole suites over the stand-in, with generate from the fake abslam and eval from the real one.
class SystemsSuite : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_regular_file(REAL_ABSLAM)) GTEST_SKIP() << "abslam not built: " << REAL_ABSLAM;
    // Spaces and a shell command in the path: every placeholder holding it stays one argument.
    root_ = TempRoot("suite") / "dir with space; rm -rf victim";
    fs::create_directories(root_ / "scen");
    fs::create_directories(root_ / "victim");
    std::ofstream(root_ / "scen" / "road.yaml") << "name: road\n# fake: ate=0.4\n";
    hybrid_ = root_ / "hybrid.sh";
    std::ofstream(hybrid_) << "#!/bin/bash\ncase \"$1\" in eval) exec '" << REAL_ABSLAM
                           << "' \"$@\";; *) exec '" << kFake << "' \"$@\";; esac\n";
    ::chmod(hybrid_.c_str(), 0755);
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_.parent_path());
  }
  // A system file for the stand-in.
  std::string System(const std::string& name, const std::string& format, const std::string& behave,
                     const std::string& output_block, const std::string& extra = "") {
    const fs::path file = root_ / (name + ".yaml");
    std::ofstream(file) << "name: " << name << "\nargv: [\"" << STANDIN_SYSTEM
                        << "\", \"--gt\", \"{seq_dir}/groundtruth.txt\", \"--format\", \"" << format
                        << "\", \"--out\", \"{out_dir}/out.txt\", \"--also-tum\", "
                           "\"{out_dir}/also.tum\", \"--seed\", \"{seed}\", \"--behave\", \""
                        << behave << "\", \"--args\", \"args.txt\", \"--noise\", \"0.05\"]\n"
                        << "output: " << output_block << "\n"
                        << extra;
    return file.string();
  }
  SuiteOptions Options(const std::string& systems) {
    SuiteOptions o;
    o.inputs = {(root_ / "scen").string()};
    o.modes = systems;
    o.runner.abslam_exe = hybrid_.string();
    o.runner.report_dir = root_ / "rep";
    o.runner.cache_dir = root_ / "cache";
    o.runner.parallel = 2;
    o.runner.job_timeout_s = 30;
    o.no_baseline = true;
    o.duration_s = 12;
    return o;
  }
  json Rec(const std::string& id) {
    const json root = json::parse(ReadFileToString(root_ / "rep" / "results.json"));
    for (const auto& r : root["results"]) {
      if (r["job_id"] == id) return r;
    }
    return nullptr;
  }
  fs::path root_, hybrid_;
};

TEST_F(SystemsSuite, FormatsOutcomesAndAteMatchingEval) {
  const std::string systems =
      System("tum-s", "tum", "ok", "{path: out.txt, format: tum, time_unit: s}") + "," +
      System("tum-ns", "tum_ns", "crash_after", "{path: \"o*.txt\", format: tum}") + "," +
      System("euroc", "euroc_csv", "fail_after", "{path: out.txt, format: euroc_csv}") + "," +
      System("kitti", "kitti", "ok", "{path: out.txt, format: kitti_poses}") + "," +
      System("before", "tum", "crash_before", "{path: out.txt}") + "," +
      System("silent", "tum", "no_output", "{path: out.txt}") + "," +
      System("hang", "tum", "hang", "{path: out.txt}", "timeout_s: 1\n") + ",ab";
  SuiteOptions o = Options(systems);
  EXPECT_EQ(RunSuite(o), 0) << "a system's misbehaviour is an outcome, not a failed suite";
  const std::map<std::string, std::string> want = {{"tum-s", "ok"},
                                                   {"tum-ns", "ok_nonzero_exit"},
                                                   {"euroc", "ok_nonzero_exit"},
                                                   {"kitti", "ok"},
                                                   {"before", "crash"},
                                                   {"silent", "no_output"},
                                                   {"hang", "timeout"},
                                                   {"ab", "ok"}};
  for (const auto& [name, outcome] : want) {
    const json r = Rec("road__" + name);
    ASSERT_TRUE(r.is_object()) << name;
    EXPECT_EQ(r.value("outcome", ""), outcome) << name << ": " << r.dump();
    EXPECT_EQ(r.value("system", ""), name);
    EXPECT_EQ(r.value("mode", ""), name);
    EXPECT_EQ(r.value("repeat", -1), 0);
    EXPECT_FALSE(r.contains("error")) << name;
    if (name == "ab") continue;
    const json run = json::parse(ReadFileToString(root_ / "rep" / r.value("run_json", "")));
    EXPECT_EQ(run["binary_sha256"].get<std::string>().size(), 64u);
    EXPECT_EQ(run.value("timed_out", false), name == "hang");
    // The ATE through the plug-in against `abslam eval` on the same poses in seconds.
    if (outcome == "ok" || outcome == "ok_nonzero_exit") {
      const fs::path work = root_ / "rep" / r.value("out_dir", "");
      const fs::path json_out = root_ / (name + "-eval.json");
      const ProcessResult ev = RunProcess(
          {REAL_ABSLAM, "eval", (fs::path(r.value("sequence", "")) / "groundtruth.txt").string(),
           (work / "also.tum").string(), "--json", json_out.string()},
          root_ / "eval.log", 60);
      ASSERT_TRUE(ev.Ok()) << ReadFileToString(root_ / "eval.log");
      const json e = json::parse(ReadFileToString(json_out));
      EXPECT_NEAR(r["ate"]["rmse"].get<double>(), e["ate"]["rmse"].get<double>(), 1e-9) << name;
      EXPECT_NEAR(r["ate_pct"].get<double>(), e["ate_pct"].get<double>(), 1e-9) << name;
      EXPECT_NEAR(r["scale"].get<double>(), 2.0, 0.05) << name << ": the stand-in scales by 0.5";
      EXPECT_EQ(r.value("completion", 0.0), 1.0) << name;
      // Safety: the folder's path, with its spaces and "; rm -rf", arrived as one argument.
      const std::string args = ReadFileToString(work / "args.txt");
      EXPECT_NE(args.find("\n" + fs::absolute(r.value("sequence", "")).lexically_normal().string() +
                          "/groundtruth.txt\n"),
                std::string::npos)
          << args;
    }
  }
  EXPECT_EQ(Rec("road__tum-ns").value("time_unit", ""), "ns");
  EXPECT_EQ(Rec("road__kitti").value("time_unit", ""), "frame index");
  EXPECT_TRUE(fs::is_directory(root_ / "victim"));
  // The report heads its columns with what each system is.
  const std::string md = ReadFileToString(root_ / "rep" / "report.md");
  EXPECT_NE(md.find("abslam ab ATE"), std::string::npos);
  EXPECT_NE(md.find("ok_nonzero_exit"), std::string::npos);
  EXPECT_EQ(md.find("ORB-SLAM3 (orb)"), std::string::npos);
  const json root = json::parse(ReadFileToString(root_ / "rep" / "results.json"));
  EXPECT_EQ(root["aggregates"].size(), 8u);
}

TEST_F(SystemsSuite, RepeatsAreJobsWithTheirOwnSeedAndAggregate) {
  const std::string sys =
      System("noisy", "tum", "ok", "{path: out.txt}", "repeats: 3\ndeterministic: false\n");
  SuiteOptions o = Options(sys);
  EXPECT_EQ(RunSuite(o), 0);
  std::set<double> ates;
  for (int r = 0; r < 3; ++r) {
    const json rec = Rec("road__noisy__r" + std::to_string(r));
    ASSERT_TRUE(rec.is_object()) << r;
    EXPECT_EQ(rec.value("repeat", -1), r);
    ates.insert(rec["ate"]["rmse"].get<double>());
  }
  EXPECT_EQ(ates.size(), 3u) << "the stand-in's noise follows {seed}";
  const json root = json::parse(ReadFileToString(root_ / "rep" / "results.json"));
  ASSERT_EQ(root["aggregates"].size(), 1u);
  const json& a = root["aggregates"][0];
  EXPECT_EQ(a["runs"], 3);
  EXPECT_EQ(a["successes"], 3);
  EXPECT_DOUBLE_EQ(a["ate"]["median"].get<double>(), *std::next(ates.begin()));
  // Every repeat is a job of its own in a shard: shard 2/2 holds 2 of the 3.
  o.shard = "2/2";
  o.runner.report_dir = root_ / "shard2";
  EXPECT_EQ(RunSuite(o), 0);
  const json s2 = json::parse(ReadFileToString(root_ / "shard2" / "results.json"));
  EXPECT_EQ(s2["results"].size(), 2u);
  // Resume keeps complete repeats.
  o.shard.clear();
  o.runner.report_dir = root_ / "rep";
  o.runner.resume = true;
  const std::string calls = (root_ / "calls.txt").string();
  ::setenv("FAKE_CALLS", calls.c_str(), 1);
  EXPECT_EQ(RunSuite(o), 0);
  EXPECT_FALSE(fs::exists(calls)) << "nothing generated again";
  ::unsetenv("FAKE_CALLS");
}

TEST_F(SystemsSuite, UnsetVariableStopsTheSuiteBeforeAnyJob) {
  const fs::path file = root_ / "env.yaml";
  std::ofstream(file) << "name: needs-env\nargv: [\"${ABSLAM_TEST_SURELY_UNSET}/bin/slam\"]\n"
                         "output: {path: traj.txt}\n";
  ::unsetenv("ABSLAM_TEST_SURELY_UNSET");
  SuiteOptions o = Options("ab," + file.string());
  const std::string e = ErrorOf([&] { RunSuite(o); });
  EXPECT_NE(e.find(file.string() + ": argv[0]: environment variable ABSLAM_TEST_SURELY_UNSET"),
            std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(root_ / "cache")) << "a job ran";
  // An unknown placeholder: exit 2 too.
  std::ofstream(file) << "name: typo\nargv: [\"/bin/true\", \"{seqdir}\"]\noutput: {path: t}\n";
  EXPECT_NE(ErrorOf([&] { RunSuite(o); }).find("unknown placeholder {seqdir}"), std::string::npos);
}

}  // namespace
}  // namespace abslam::suite
