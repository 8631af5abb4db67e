// Map data: the 64x48 grid search against brute force, the epipolar-band cell walk, covisibility
// weights (edges at >= 15 shared points), point replacement and keyframe removal, and flow-only
// keypoints appended to copies of one frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "slam/map/descriptor.h"
#include "slam/map/map.h"

namespace abslam {
namespace {

Frame MakeFrame(EntityId id, const std::vector<cv::Point2f>& pts, const PinholeCamera& cam) {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc(static_cast<int>(pts.size()), 32, CV_8U, cv::Scalar(0));
  for (size_t i = 0; i < pts.size(); ++i)
    kps.emplace_back(pts[i], 31.f, 0.f, 1.f, static_cast<int>(i % 3));
  return Frame(id, 0, kps, desc, cam, ScalePyramid::Make(8, 1.2), ImageBounds::Of(cam));
}

std::vector<cv::Point2f> RandomPoints(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.f, 639.f), uy(0.f, 479.f);
  std::vector<cv::Point2f> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(ux(rng), uy(rng));
  return pts;
}

TEST(FeatureGrid, InAreaMatchesBruteForce) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  const std::vector<cv::Point2f> pts = RandomPoints(2000, 1);
  const Frame f = MakeFrame(1, pts, cam);
  for (const auto& [x, y, r] : std::vector<std::tuple<double, double, double>>{
           {100, 100, 15}, {320, 240, 40}, {5, 470, 30}}) {
    std::vector<int> expect;
    for (int i = 0; i < f.N(); ++i) {
      // The rounding grid drops the last half cell on the right and bottom (ORB-SLAM's quirk).
      if (std::abs(pts[i].x - x) < r && std::abs(pts[i].y - y) < r && pts[i].x < 640 - 5 &&
          pts[i].y < 480 - 5 && f.keypoints[i].octave >= 1 && f.keypoints[i].octave <= 2) {
        expect.push_back(i);
      }
    }
    const std::vector<int> got = f.GetFeaturesInArea(x, y, r, 1, 2);
    std::vector<int> got_inner;
    for (int i : got) {
      if (pts[i].x < 640 - 5 && pts[i].y < 480 - 5) got_inner.push_back(i);
    }
    EXPECT_EQ(got_inner, expect);
  }
}

// The unordered form returns the same set in cell order, into a reused buffer.
TEST(FeatureGrid, InAreaUnorderedHoldsTheSameKeypoints) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  const std::vector<cv::Point2f> pts = RandomPoints(2000, 2);
  const Frame f = MakeFrame(1, pts, cam);
  std::vector<int> buffer = {7, 7, 7};  // cleared first
  for (const auto& [x, y, r] : std::vector<std::tuple<double, double, double>>{
           {100, 100, 15}, {320, 240, 40}, {5, 470, 30}, {-100, -100, 10}}) {
    const std::vector<int> sorted = f.GetFeaturesInArea(x, y, r);
    f.grid.InAreaUnordered(f.keypoints_un, x, y, r, &buffer);
    std::vector<int> got = buffer;
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, sorted);
    if (x > 0) EXPECT_GT(sorted.size(), 0u);
  }
}

// A subset grid answers a window with the subset's members of the full grid's answer.
TEST(FeatureGrid, SubsetKeepsOnlyTheChosenIndices) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  const std::vector<cv::Point2f> pts = RandomPoints(2000, 4);
  const Frame f = MakeFrame(1, pts, cam);
  std::vector<bool> keep(pts.size());
  for (size_t i = 0; i < keep.size(); ++i) keep[i] = i % 3 == 0;
  const FeatureGrid subset = f.grid.Subset(keep);
  std::vector<int> got;
  for (const auto& [x, y, r] : std::vector<std::tuple<double, double, double>>{
           {100, 100, 30}, {320, 240, 40}, {590, 40, 30}}) {
    std::vector<int> expect;
    for (int i : f.GetFeaturesInArea(x, y, r)) {
      if (keep[i]) expect.push_back(i);
    }
    subset.InAreaUnordered(f.keypoints_un, x, y, r, &got);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expect);
    EXPECT_GT(expect.size(), 0u);
  }
}

// NearestTwo over packed rows gives what offering every row in order gives, ties included.
TEST(Descriptors, NearestTwoMatchesOfferingEveryRow) {
  std::mt19937 rng(3);
  cv::Mat rows(500, 32, CV_8U);
  cv::randu(rows, 0, 256);
  rows.row(17).copyTo(rows.row(300));  // a tie for the queries near row 17
  for (int q = 0; q < 40; ++q) {
    cv::Mat query = rows.row(static_cast<int>(rng() % 500)).clone();
    query.at<uint8_t>(0, static_cast<int>(rng() % 32)) ^= static_cast<uint8_t>(1u << (rng() % 8));
    if (q == 0) rows.row(17).copyTo(query);
    BestTwoDistances expect;
    for (int j = 0; j < rows.rows; ++j)
      expect.Offer(HammingDistance256(query.ptr<uint8_t>(), rows.ptr<uint8_t>(j)), j);
    const BestTwoDistances got = NearestTwo(query.ptr<uint8_t>(), rows.ptr<uint8_t>(), rows.rows);
    EXPECT_EQ(got.best, expect.best);
    EXPECT_EQ(got.second, expect.second);
    EXPECT_EQ(got.index, expect.index);
    if (q == 0) {
      EXPECT_EQ(got.index, 17);  // the first of the tied rows
      EXPECT_EQ(got.best, 0);
      EXPECT_EQ(got.second, 0);
    }
  }
  EXPECT_EQ(NearestTwo(rows.ptr<uint8_t>(), rows.ptr<uint8_t>(), 0).index, -1);
}

// Copies of a frame share its descriptor buffer; rows appended to each copy stay its own, also
// when the buffer has spare rows from an earlier append.
TEST(Frame, FlowOnlyKeypointsOnCopiesKeepTheirOwnDescriptors) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  Frame a = MakeFrame(1, RandomPoints(20, 3), cam);
  const cv::Mat row1(1, 32, CV_8U, cv::Scalar(1));
  a.AddFlowOnlyKeypoint({100.f, 100.f}, row1, 0, 0.f);  // push_back leaves spare rows
  Frame b = a;
  const cv::Mat row_a(1, 32, CV_8U, cv::Scalar(7)), row_b(1, 32, CV_8U, cv::Scalar(9));
  const int ia = a.AddFlowOnlyKeypoint({200.f, 120.f}, row_a, 0, 0.f);
  const int ib = b.AddFlowOnlyKeypoint({300.f, 140.f}, row_b, 1, 0.f);
  ASSERT_EQ(ia, 21);
  ASSERT_EQ(ib, 21);
  EXPECT_EQ(a.descriptors.rows, 22);
  EXPECT_EQ(b.descriptors.rows, 22);
  EXPECT_EQ(a.descriptors.at<uint8_t>(ia, 5), 7);
  EXPECT_EQ(b.descriptors.at<uint8_t>(ib, 5), 9);
  EXPECT_EQ(a.descriptors.at<uint8_t>(20, 0), 1);
  EXPECT_EQ(b.descriptors.at<uint8_t>(20, 0), 1);
  EXPECT_TRUE(a.flow_only[ia]);
  EXPECT_FALSE(a.flow_only[3]);
}

TEST(FeatureGrid, NearLineCoversTheBand) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  const std::vector<cv::Point2f> pts = RandomPoints(3000, 2);
  const Frame f = MakeFrame(1, pts, cam);
  for (const auto& [a, b, c] : std::vector<std::tuple<double, double, double>>{
           {0.3, 1.0, -200}, {1.0, 0.1, -300}, {1, -1, 10}}) {
    std::vector<int> got = f.grid.NearLine(a, b, c, 6.0);
    std::sort(got.begin(), got.end());
    const double n = std::hypot(a, b);
    int inside = 0;
    for (int i = 0; i < f.N(); ++i) {
      if (pts[i].x >= 640 - 5 || pts[i].y >= 480 - 5) continue;
      if (std::abs(a * pts[i].x + b * pts[i].y + c) / n <= 6.0) {
        ++inside;
        EXPECT_TRUE(std::binary_search(got.begin(), got.end(), i)) << "point " << i << " missed";
      }
    }
    EXPECT_GT(inside, 10);
    EXPECT_LT(got.size(), pts.size() / 4);  // a band, not the image
  }
}

TEST(FeatureGrid, NearSegmentCoversTheSegmentBandOnly) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  const std::vector<cv::Point2f> pts = RandomPoints(3000, 3);
  const Frame f = MakeFrame(1, pts, cam);
  for (const auto& [x0, y0, x1, y1] :
       std::vector<std::tuple<double, double, double, double>>{{100, 100, 300, 160},
                                                               {400, 50, 380, 400},
                                                               {-200, 240, 200, 260},
                                                               {320, 240, 320, 240}}) {
    std::vector<int> got;
    f.grid.NearSegment(x0, y0, x1, y1, 6.0, &got);
    std::sort(got.begin(), got.end());
    const Eigen::Vector2d a(x0, y0), b(x1, y1);
    int inside = 0;
    for (int i = 0; i < f.N(); ++i) {
      if (pts[i].x >= 640 - 5 || pts[i].y >= 480 - 5) continue;
      const Eigen::Vector2d p(pts[i].x, pts[i].y);
      const double len2 = (b - a).squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      if ((p - (a + t * (b - a))).norm() <= 6.0) {
        ++inside;
        EXPECT_TRUE(std::binary_search(got.begin(), got.end(), i)) << "point " << i << " missed";
      }
    }
    std::vector<int> line;
    f.grid.NearLine(a.y() - b.y(), b.x() - a.x(), a.x() * b.y() - b.x() * a.y(), 6.0, &line);
    if ((b - a).norm() > 0) {
      EXPECT_LE(got.size(), line.size());
    }
    EXPECT_LT(got.size(), pts.size() / 8);  // the segment's band, not the image
    if ((b - a).norm() > 100) {
      EXPECT_GT(inside, 5);
    }
  }
}

TEST(Covisibility, EdgesAtFifteenSharedPointsAndReplacement) {
  const PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90);
  Map map(0);
  const std::vector<cv::Point2f> pts = RandomPoints(100, 3);
  KeyFrame* a = map.CreateKeyFrame(MakeFrame(1, pts, cam));
  KeyFrame* b = map.CreateKeyFrame(MakeFrame(2, pts, cam));
  KeyFrame* c = map.CreateKeyFrame(MakeFrame(3, pts, cam));
  std::vector<MapPoint*> points;
  for (int i = 0; i < 30; ++i) {
    MapPoint* p = map.CreateMapPoint(Eigen::Vector3d(i, 0, 10), a);
    p->AddObservation(a, i);
    a->SetMapPoint(i, p);
    p->AddObservation(b, i);
    b->SetMapPoint(i, p);
    if (i < 10) {  // c shares only 10 points with a and b
      p->AddObservation(c, i);
      c->SetMapPoint(i, p);
    }
    points.push_back(p);
  }
  a->UpdateConnections();
  b->UpdateConnections();
  c->UpdateConnections();
  EXPECT_EQ(a->Weight(b), 30);
  EXPECT_EQ(b->Weight(a), 30);
  EXPECT_EQ(a->GetCovisiblesByWeight(15), std::vector<KeyFrame*>{b});
  // Below 15 everywhere: c links only to its best keyframe (the lower id on a tie).
  EXPECT_EQ(c->GetCovisibles().size(), 1u);
  EXPECT_EQ(c->parent(), a);

  // Replace point 0 by point 1's twin: observations move, the old point is bad.
  MapPoint* twin = map.CreateMapPoint(Eigen::Vector3d(0, 0, 10), a);
  twin->AddObservation(a, 50);
  a->SetMapPoint(50, twin);
  points[0]->Replace(twin);
  EXPECT_TRUE(points[0]->bad());
  EXPECT_EQ(points[0]->Resolve(), twin);
  EXPECT_EQ(b->MapPointAt(0), twin);
  EXPECT_EQ(a->MapPointAt(0), nullptr);   // a already saw the twin elsewhere
  EXPECT_EQ(twin->NumObservations(), 3);  // a (50), b (0), c (0)

  // Removing b: its observations go, c's parent stays valid.
  b->SetBadFlag();
  EXPECT_TRUE(b->bad());
  EXPECT_EQ(map.NumKeyFrames(), 2);
  EXPECT_EQ(a->Weight(b), 0);
  for (MapPoint* p : points) {
    if (!p->bad()) {
      EXPECT_FALSE(p->IsInKeyFrame(b));
    }
  }
}

}  // namespace
}  // namespace abslam
