// The drive family's range sensors: the vehicle lidar on hand-built scenes (a car ahead, to the
// left for either beam direction, out of range, hidden, the ego itself), the analytic scan against
// brute force on thousands of random and adversarial scenes, and the distance detectors' beam
// order and their grid walk against brute force.
#include "covey/envs/drive/lidar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "covey/core/random.h"
#include "covey/envs/drive/beam_fan.h"
#include "covey/envs/drive/distance_detector.h"
#include "covey/envs/drive/spatial_grid.h"

namespace covey::testing {
namespace {

using drive::BeamTurn;
using drive::OrientedRect;
using drive::Vec2;

constexpr double kLength025 = 4.51;
constexpr double kLengthHead = 4.515;
constexpr double kWidth = 1.852;

OrientedRect lidar_car(double x, double y, double heading, double length = kLengthHead) {
  return OrientedRect::from_heading({x, y}, heading, length / 2, kWidth / 2);
}

std::vector<int32_t> lidar_all(size_t n) {
  std::vector<int32_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<int32_t>(i);
  return v;
}

// Scans rects[ego]'s lidar with every rectangle as a candidate.
std::vector<double> lidar_scan(const drive::Lidar& lidar, const std::vector<OrientedRect>& rects,
                               int32_t ego) {
  std::vector<double> out(lidar.beams());
  lidar.scan(rects[ego].centre, rects[ego].axis, rects, lidar_all(rects.size()), ego, out.data());
  return out;
}

TEST(DriveLidar, ACarStraightAheadAt10MetresGivesBeam0ItsRearFaceExactly) {
  for (const double length : {kLength025, kLengthHead}) {
    for (const BeamTurn turn : {BeamTurn::kCounterClockwise, BeamTurn::kClockwise}) {
      const drive::Lidar lidar(drive::vehicle_lidar_fan(turn));
      const std::vector<OrientedRect> rects = {lidar_car(0, 0, 0, length),
                                               lidar_car(10, 0, 0, length)};
      const std::vector<double> v = lidar_scan(lidar, rects, 0);
      EXPECT_EQ(v[0], (10.0 - length / 2) / 40.0);
      // 5 degrees off still meets the rear face; straight back sees nothing.
      EXPECT_LT(v[1], 1.0);
      EXPECT_LT(v[71], 1.0);
      EXPECT_EQ(v[36], 1.0);
    }
  }
}

TEST(DriveLidar, ACarToTheLeftIsBeam18CounterClockwiseAnd54Clockwise) {
  const std::vector<OrientedRect> rects = {lidar_car(0, 0, 0), lidar_car(0, 10, 0)};
  const std::vector<double> ccw =
      lidar_scan(drive::Lidar(drive::vehicle_lidar_fan(BeamTurn::kCounterClockwise)), rects, 0);
  const std::vector<double> cw =
      lidar_scan(drive::Lidar(drive::vehicle_lidar_fan(BeamTurn::kClockwise)), rects, 0);
  const double side = (10.0 - kWidth / 2) / 40.0;
  EXPECT_NEAR(ccw[18], side, 1e-12);
  EXPECT_EQ(ccw[54], 1.0);
  EXPECT_NEAR(cw[54], side, 1e-12);
  EXPECT_EQ(cw[18], 1.0);
  // The two versions number the same physical beams in opposite directions.
  for (int k = 0; k < 72; ++k) EXPECT_NEAR(ccw[k], cw[(72 - k) % 72], 1e-12) << "beam " << k;
}

TEST(DriveLidar, ACarBeyond40MetresIsAMiss) {
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kHeadBeamTurn));
  const std::vector<double> far = lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(42.3, 0, 0)}, 0);
  for (int k = 0; k < 72; ++k) EXPECT_EQ(far[k], 1.0) << "beam " << k;
  // Its rear face at exactly 40 m still counts, at value 1.
  const std::vector<double> edge =
      lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(42.0, 0, 0, 4.0)}, 0);
  EXPECT_EQ(edge[0], 1.0);
  const std::vector<double> near =
      lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(41.9, 0, 0, 4.0)}, 0);
  EXPECT_EQ(near[0], (41.9 - 2.0) / 40.0);
}

TEST(DriveLidar, TheEgoIsNeverHit) {
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kV025BeamTurn));
  const std::vector<double> alone = lidar_scan(lidar, {lidar_car(3, 4, 0.7)}, 0);
  for (int k = 0; k < 72; ++k) EXPECT_EQ(alone[k], 1.0);
  std::vector<double> brute(72);
  const std::vector<OrientedRect> rects = {lidar_car(20, 0, 0), lidar_car(3, 4, 0.7)};
  lidar.scan_brute_force(rects[1].centre, rects[1].axis, rects, 1, brute.data());
  EXPECT_EQ(lidar_scan(lidar, rects, 1), brute);
  int hit = 0;
  for (const double v : brute) hit += v < 1.0;
  EXPECT_GT(hit, 0);
  EXPECT_LT(hit, 10);
}

TEST(DriveLidar, ACarBehindAnotherIsHidden) {
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kHeadBeamTurn));
  const std::vector<double> both =
      lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(20, 0, 0), lidar_car(10, 0, 0)}, 0);
  EXPECT_EQ(both[0], (10.0 - kLengthHead / 2) / 40.0);
  const std::vector<double> back = lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(20, 0, 0)}, 0);
  EXPECT_EQ(back[0], (20.0 - kLengthHead / 2) / 40.0);
}

TEST(DriveLidar, AnOriginInsideAnotherCarReadsZeroOnEveryBeam) {
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kHeadBeamTurn));
  const std::vector<double> v = lidar_scan(lidar, {lidar_car(0, 0, 0), lidar_car(1, 0.3, 0.2)}, 0);
  for (int k = 0; k < 72; ++k) EXPECT_EQ(v[k], 0.0);
}

TEST(DriveLidar, BadFansAndAShortScratchAreRefused) {
  const drive::Lidar lidar(drive::vehicle_lidar_fan(BeamTurn::kClockwise));
  drive::VehicleGrid grid({{-10.0, -10.0}, {10.0, 10.0}}, 5.0, 4);
  const std::vector<OrientedRect> rects = {lidar_car(0, 0, 0)};
  grid.rebuild(rects);
  std::vector<int32_t> scratch(3);
  std::vector<double> out(72);
  EXPECT_THROW(lidar.scan(grid, rects, 0, scratch, out.data()), std::invalid_argument);
  EXPECT_THROW(drive::Lidar({0, 0.0, 40.0, BeamTurn::kClockwise}), std::invalid_argument);
  EXPECT_THROW(drive::Lidar({72, 0.0, 0.0, BeamTurn::kClockwise}), std::invalid_argument);
  EXPECT_THROW(drive::Lidar({72, 0.0, NAN, BeamTurn::kClockwise}), std::invalid_argument);
  EXPECT_THROW(drive::Lidar({72, 7.0, 40.0, BeamTurn::kClockwise}), std::invalid_argument);
}

// A rectangle with a corner exactly where beam k of a vehicle at origin facing forward passes
// `distance` away: the grazing case the angular interval must not cut off.
OrientedRect lidar_grazing(FastRandom& random, const drive::BeamTable& table, Vec2 origin,
                           Vec2 forward) {
  const int k = static_cast<int>(random.integer_below(table.beams()));
  const Vec2 corner = origin + random.uniform(0.5, 45.0) * table.direction(forward, k);
  const double hl = random.uniform(0.2, 3.0);
  const double hw = random.uniform(0.2, 1.5);
  const Vec2 axis = drive::unit_vector(random.uniform(-std::numbers::pi, std::numbers::pi));
  const double sl = random.next_double() < 0.5 ? 1.0 : -1.0;
  const double sw = random.next_double() < 0.5 ? 1.0 : -1.0;
  return {corner - sl * hl * axis - sw * hw * drive::perp(axis), axis, hl, hw};
}

// Scenes: spread over an intersection-sized square, crowded round the ego, or grazing beams.
std::vector<OrientedRect> lidar_random_scene(FastRandom& random, const drive::BeamTable& table,
                                             int kind) {
  const int n = 1 + static_cast<int>(random.integer_below(40));
  std::vector<OrientedRect> rects;
  const Vec2 ego{random.uniform(-60, 60), random.uniform(-60, 60)};
  const double ego_heading = random.uniform(-std::numbers::pi, std::numbers::pi);
  rects.push_back(lidar_car(ego.x, ego.y, ego_heading));
  for (int i = 1; i < n; ++i) {
    if (kind == 0) {
      rects.push_back(
          lidar_car(random.uniform(-75, 75), random.uniform(-75, 75), random.uniform(-std::numbers::pi, std::numbers::pi)));
    } else if (kind == 1) {
      const Vec2 c = ego + Vec2{random.uniform(-9, 9), random.uniform(-9, 9)};
      rects.push_back(OrientedRect::from_heading(
          c, random.uniform(-std::numbers::pi, std::numbers::pi), random.uniform(0.05, 4.0), random.uniform(0.05, 2.0)));
    } else {
      rects.push_back(lidar_grazing(random, table, ego, rects[0].axis));
    }
  }
  return rects;
}

void lidar_expect_analytic_equals_brute_force(const drive::BeamFan& fan, uint64_t seed,
                                              int scenes) {
  const drive::Lidar lidar(fan);
  FastRandom random(seed);
  drive::VehicleGrid grid({{-80.0, -80.0}, {80.0, 80.0}}, 10.0, 64);
  std::vector<int32_t> candidates(64);
  std::vector<double> analytic(fan.beams);
  std::vector<double> brute(fan.beams);
  int hits = 0;
  for (int scene = 0; scene < scenes; ++scene) {
    const std::vector<OrientedRect> rects = lidar_random_scene(random, lidar.table(), scene % 3);
    grid.rebuild(rects);
    // The first vehicle and a couple of others scan.
    for (const int32_t ego :
         {0, static_cast<int32_t>(rects.size() / 2), static_cast<int32_t>(rects.size() - 1)}) {
      lidar.scan(grid, rects, ego, candidates, analytic.data());
      lidar.scan_brute_force(rects[ego].centre, rects[ego].axis, rects, ego, brute.data());
      for (int k = 0; k < fan.beams; ++k) {
        ASSERT_EQ(analytic[k], brute[k]) << "scene " << scene << " ego " << ego << " beam " << k;
        hits += brute[k] < 1.0;
      }
    }
  }
  EXPECT_GT(hits, scenes);
}

TEST(DriveLidar, AnalyticScanEqualsBruteForceBitForBitCounterClockwise) {
  lidar_expect_analytic_equals_brute_force(drive::vehicle_lidar_fan(BeamTurn::kCounterClockwise),
                                           21, 3000);
}

TEST(DriveLidar, AnalyticScanEqualsBruteForceBitForBitClockwise) {
  lidar_expect_analytic_equals_brute_force(drive::vehicle_lidar_fan(BeamTurn::kClockwise), 22,
                                           3000);
}

TEST(DriveLidar, AnalyticScanEqualsBruteForceForOtherFans) {
  lidar_expect_analytic_equals_brute_force(drive::side_detector_fan(BeamTurn::kClockwise), 23,
                                           1000);
  lidar_expect_analytic_equals_brute_force({7, 0.3, 25.0, BeamTurn::kCounterClockwise}, 24, 1000);
  lidar_expect_analytic_equals_brute_force({360, -2.0, 60.0, BeamTurn::kClockwise}, 25, 300);
}

// A straight road along x: the yellow centre line at y = +5, a white side line at y = -7, and
// a broken line at y = +2 in 2 m dashes every 4 m, all as 4 m chord boxes; a sidewalk box beyond
// the white line and one between the car and the yellow line's far end.
drive::StaticBoxGrid lidar_straight_road() {
  std::vector<OrientedRect> boxes;
  std::vector<uint32_t> tags;
  const double t = 0.0375;
  for (double x = -100; x < 100; x += 4) {
    boxes.push_back(drive::segment_box({x, 5}, {x + 4, 5}, t));
    tags.push_back(drive::kYellowLineTag);
    boxes.push_back(drive::segment_box({x, -7}, {x + 4, -7}, t));
    tags.push_back(drive::kWhiteLineTag);
    boxes.push_back(drive::segment_box({x - 1, 2}, {x + 1, 2}, t));
    tags.push_back(drive::kBrokenLineTag);
    boxes.push_back(drive::segment_box({x, -8.6}, {x + 4, -8.6}, 1.5));
    tags.push_back(drive::kSidewalkTag);
  }
  boxes.push_back(drive::segment_box({-30, -1}, {-30, 1}, 1.0));
  tags.push_back(drive::kSidewalkTag);
  return drive::StaticBoxGrid(std::move(boxes), std::move(tags), 10.0);
}

TEST(DriveLidar, DetectorsReadLeftBackRightFrontInHeadAndRightBackLeftFrontIn025) {
  const drive::StaticBoxGrid road = lidar_straight_road();
  const double t = 0.0375;
  double v[4];
  const drive::DistanceDetector side_head(drive::side_detector_fan(drive::kHeadBeamTurn),
                                          drive::kSideDetectorMask);
  side_head.detect(road, {0.0, 0.0}, {1.0, 0.0}, v);
  EXPECT_NEAR(v[0], (5 - t) / 50, 1e-15);  // left: the yellow line
  EXPECT_EQ(v[1], 1.0);                    // back: the sidewalk box is not sensed
  EXPECT_NEAR(v[2], (7 - t) / 50, 1e-15);  // right: the white line
  EXPECT_EQ(v[3], 1.0);
  const drive::DistanceDetector side_025(drive::side_detector_fan(drive::kV025BeamTurn),
                                         drive::kSideDetectorMask);
  side_025.detect(road, {0.0, 0.0}, {1.0, 0.0}, v);
  EXPECT_NEAR(v[0], (7 - t) / 50, 1e-15);
  EXPECT_NEAR(v[2], (5 - t) / 50, 1e-15);
  // The lane-line detector also sees the dash at y = 2 (x in [-1, 1]) and reaches 20 m only.
  const drive::DistanceDetector lane_head(drive::lane_line_detector_fan(drive::kHeadBeamTurn),
                                          drive::kLaneLineDetectorMask);
  lane_head.detect(road, {0.0, 0.0}, {1.0, 0.0}, v);
  EXPECT_NEAR(v[0], (2 - t) / 20, 1e-15);
  EXPECT_NEAR(v[2], (7 - t) / 20, 1e-15);
  // Between dashes the beam reaches the yellow line.
  lane_head.detect(road, {2.0, 0.0}, {1.0, 0.0}, v);
  EXPECT_NEAR(v[0], (5 - t) / 20, 1e-15);
  // Facing down the road's +y side: front is then the yellow line.
  side_head.detect(road, {0.0, 0.0}, {0.0, 1.0}, v);
  EXPECT_NEAR(v[3], (5 - t) / 50, 1e-15);
  EXPECT_NEAR(v[1], (7 - t) / 50, 1e-15);
}

TEST(DriveLidar, DetectorGridWalkEqualsBruteForce) {
  FastRandom random(31);
  std::vector<OrientedRect> boxes;
  std::vector<uint32_t> tags;
  // Polyline lanes of 4 m chords along random arcs, as lane edges are built.
  for (int lane = 0; lane < 40; ++lane) {
    Vec2 p{random.uniform(-80, 80), random.uniform(-80, 80)};
    double heading = random.uniform(-std::numbers::pi, std::numbers::pi);
    const double bend = random.uniform(-0.15, 0.15);
    const uint32_t tag = 1u << random.integer_below(4);
    for (int s = 0; s < 30; ++s) {
      const Vec2 q = p + 4.0 * drive::unit_vector(heading);
      boxes.push_back(drive::segment_box(p, q, tag == drive::kSidewalkTag ? 1.5 : 0.0375));
      tags.push_back(tag);
      p = q;
      heading += bend;
    }
  }
  const drive::StaticBoxGrid lines(std::move(boxes), std::move(tags), 10.0);
  int hits = 0;
  for (const drive::BeamFan& fan : {drive::side_detector_fan(BeamTurn::kClockwise),
                                    drive::lane_line_detector_fan(BeamTurn::kCounterClockwise),
                                    drive::BeamFan{72, 0.0, 20.0, BeamTurn::kClockwise}}) {
    for (const uint32_t mask : {drive::kSideDetectorMask, drive::kLaneLineDetectorMask}) {
      const drive::DistanceDetector detector(fan, mask);
      std::vector<double> grid(fan.beams);
      std::vector<double> brute(fan.beams);
      for (int q = 0; q < 400; ++q) {
        const Vec2 origin{random.uniform(-100, 100), random.uniform(-100, 100)};
        const Vec2 forward = drive::unit_vector(random.uniform(-std::numbers::pi, std::numbers::pi));
        detector.detect(lines, origin, forward, grid.data());
        detector.detect_brute_force(lines, origin, forward, brute.data());
        ASSERT_EQ(grid, brute) << "query " << q;
        for (const double v : brute) hits += v < 1.0;
      }
    }
  }
  EXPECT_GT(hits, 3000);
}

}  // namespace
}  // namespace covey::testing
