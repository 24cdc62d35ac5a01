// The drive family's plane geometry on hand-built cases: rectangle overlap (touching, rotated,
// nested, separated along each axis, and against an edge-crossing reference on random pairs),
// thick-segment contacts as MetaDrive's chord boxes make them, and ray entry distances.
#include "covey/envs/drive/geometry.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "covey/core/random.h"

namespace covey::testing {
namespace {

using drive::OrientedRect;
using drive::Vec2;

constexpr double kInf = std::numeric_limits<double>::infinity();

OrientedRect geo_rect(double x, double y, double heading, double half_length, double half_width) {
  return OrientedRect::from_heading({x, y}, heading, half_length, half_width);
}

// An axis-aligned rectangle, its axis exactly (1, 0).
OrientedRect geo_box(double x, double y, double half_length, double half_width) {
  return {{x, y}, {1.0, 0.0}, half_length, half_width};
}

// Orientation of c against the line a -> b: +1 left, -1 right, 0 on it.
int geo_orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = drive::cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}

bool geo_segments_cross(Vec2 p1, Vec2 p2, Vec2 q1, Vec2 q2) {
  return geo_orientation(p1, p2, q1) * geo_orientation(p1, p2, q2) <= 0 &&
         geo_orientation(q1, q2, p1) * geo_orientation(q1, q2, p2) <= 0;
}

// Two convex quadrilaterals meet iff an edge of one crosses an edge of the other or one holds a
// corner of the other: a reference that shares nothing with the separating-axis test.
bool geo_reference_overlap(const OrientedRect& a, const OrientedRect& b) {
  const auto ca = a.corners();
  const auto cb = b.corners();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (geo_segments_cross(ca[i], ca[(i + 1) % 4], cb[j], cb[(j + 1) % 4])) return true;
    }
  }
  return drive::contains(a, cb[0]) || drive::contains(b, ca[0]);
}

TEST(DriveGeometry, CornersRunCounterClockwiseFromFrontLeft) {
  const auto c = geo_box(1.0, 2.0, 2.0, 1.0).corners();
  EXPECT_EQ(c[0], (Vec2{3.0, 3.0}));
  EXPECT_EQ(c[1], (Vec2{-1.0, 3.0}));
  EXPECT_EQ(c[2], (Vec2{-1.0, 1.0}));
  EXPECT_EQ(c[3], (Vec2{3.0, 1.0}));
  const drive::Aabb b = geo_rect(0.0, 0.0, std::numbers::pi / 2, 2.0, 1.0).bounds();
  EXPECT_NEAR(b.lo.x, -1.0, 1e-15);
  EXPECT_NEAR(b.hi.y, 2.0, 1e-15);
}

TEST(DriveGeometry, RectanglesThatTouchAlongEitherAxisOverlapAndApartDoNot) {
  const OrientedRect a = geo_box(0.0, 0.0, 2.0, 1.0);
  EXPECT_TRUE(drive::overlap(a, geo_box(4.0, 0.0, 2.0, 1.0)));   // nose to tail
  EXPECT_TRUE(drive::overlap(a, geo_box(0.0, -2.0, 2.0, 1.0)));  // side by side
  EXPECT_TRUE(drive::overlap(a, geo_box(4.0, 2.0, 2.0, 1.0)));   // corner to corner
  EXPECT_FALSE(drive::overlap(a, geo_box(4.0 + 1e-9, 0.0, 2.0, 1.0)));
  EXPECT_FALSE(drive::overlap(a, geo_box(0.0, -2.0 - 1e-9, 2.0, 1.0)));
  EXPECT_FALSE(drive::overlap(a, geo_box(-4.0 - 1e-9, 0.0, 2.0, 1.0)));
}

TEST(DriveGeometry, OneInsideTheOtherOverlapsBothWays) {
  const OrientedRect big = geo_rect(5.0, -3.0, 0.3, 4.0, 3.0);
  const OrientedRect small = geo_rect(5.5, -2.5, 1.2, 0.5, 0.2);
  EXPECT_TRUE(drive::overlap(big, small));
  EXPECT_TRUE(drive::overlap(small, big));
  EXPECT_TRUE(drive::overlap(big, big));
}

TEST(DriveGeometry, ASquareTurned45DegreesMeetsAnEdgeWithItsCorner) {
  const OrientedRect a = geo_box(0.0, 0.0, 1.0, 1.0);
  // Its corner points at a's right edge from 1 + sqrt(2) away.
  EXPECT_TRUE(drive::overlap(a, geo_rect(1.0 + std::sqrt(2.0) - 1e-6, 0.0, std::numbers::pi / 4, 1.0, 1.0)));
  EXPECT_FALSE(drive::overlap(a, geo_rect(1.0 + std::sqrt(2.0) + 1e-6, 0.0, std::numbers::pi / 4, 1.0, 1.0)));
}

TEST(DriveGeometry, SeparationAlongEachOfTheFourAxesIsFound) {
  const OrientedRect a = geo_box(0.0, 0.0, 2.0, 1.0);
  EXPECT_FALSE(drive::overlap(a, geo_rect(3.5, 0.0, 0.2, 1.0, 0.2)));  // a's axis
  EXPECT_FALSE(drive::overlap(a, geo_rect(0.0, 1.6, 0.2, 1.0, 0.2)));  // a's side
  // Rectangles turned 45 degrees 0.1 m off a's corner (2, 1): their bounds overlap a's, and only
  // their own axis (nose toward the corner) or side (flank toward it) separates them.
  const double off = std::sqrt(0.5);
  const OrientedRect nose = geo_rect(2.0 + 1.1 * off, 1.0 + 1.1 * off, std::numbers::pi / 4, 1.0, 0.3);
  const OrientedRect flank = geo_rect(2.0 + 0.4 * off, 1.0 + 0.4 * off, -std::numbers::pi / 4, 1.0, 0.3);
  for (const OrientedRect& b : {nose, flank}) {
    EXPECT_TRUE(drive::overlap(a.bounds(), b.bounds()));
    EXPECT_FALSE(drive::overlap(a, b));
    EXPECT_FALSE(drive::overlap(b, a));
  }
  // 0.2 m nearer, they reach the corner.
  EXPECT_TRUE(drive::overlap(a, geo_rect(2.0 + 0.9 * off, 1.0 + 0.9 * off, std::numbers::pi / 4, 1.0, 0.3)));
  EXPECT_TRUE(drive::overlap(a, geo_rect(2.0 + 0.2 * off, 1.0 + 0.2 * off, -std::numbers::pi / 4, 1.0, 0.3)));
}

TEST(DriveGeometry, OverlapAgreesWithAnEdgeCrossingReferenceOnRandomPairs) {
  FastRandom random(17);
  int overlapping = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const OrientedRect a =
        geo_rect(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-std::numbers::pi, std::numbers::pi),
                 random.uniform(0.05, 3), random.uniform(0.05, 2));
    const OrientedRect b =
        geo_rect(random.uniform(-6, 6), random.uniform(-6, 6), random.uniform(-std::numbers::pi, std::numbers::pi),
                 random.uniform(0.05, 3), random.uniform(0.05, 2));
    const bool expected = geo_reference_overlap(a, b);
    ASSERT_EQ(drive::overlap(a, b), expected) << "trial " << trial;
    ASSERT_EQ(drive::overlap(b, a), expected) << "trial " << trial;
    overlapping += expected;
  }
  // Both outcomes are well represented.
  EXPECT_GT(overlapping, 2000);
  EXPECT_LT(overlapping, 18000);
}

TEST(DriveGeometry, SegmentBoxHasFlatEndsAtTheEndPoints) {
  const OrientedRect s = drive::segment_box({1.0, 2.0}, {4.0, 6.0}, 0.0375);
  EXPECT_EQ(s.centre, (Vec2{2.5, 4.0}));
  EXPECT_EQ(s.half_length, 2.5);
  EXPECT_EQ(s.half_width, 0.0375);
  EXPECT_EQ(s.axis, (Vec2{0.6, 0.8}));
  const OrientedRect point = drive::segment_box({1.0, 1.0}, {1.0, 1.0}, 0.5);
  EXPECT_EQ(point.half_length, 0.0);
  EXPECT_TRUE(drive::contains(point, {1.0, 1.4}));
  EXPECT_FALSE(drive::contains(point, {1.1, 1.0}));
}

TEST(DriveGeometry, AFootprintTouchesALineBoxOnlyWhenItReachesTheLineOrItsThickness) {
  const double hl = 4.515 / 2;
  const double hw = 1.852 / 2;
  const Vec2 a{0.0, 2.0};
  const Vec2 b{4.0, 2.0};
  const double t = 0.0375;
  // The footprint's top edge against the line's lower face at y = 2 - t.
  EXPECT_FALSE(
      drive::overlaps_thick_segment(geo_rect(2.0, 2.0 - t - hw - 1e-9, 0.0, hl, hw), a, b, t));
  EXPECT_TRUE(
      drive::overlaps_thick_segment(geo_rect(2.0, 2.0 - t - hw + 1e-9, 0.0, hl, hw), a, b, t));
  // Straddling it, and reaching its upper face from above.
  EXPECT_TRUE(drive::overlaps_thick_segment(geo_rect(2.0, 2.0, 0.3, hl, hw), a, b, t));
  EXPECT_TRUE(drive::overlaps_thick_segment(geo_box(2.0, 2.0 + t + hw - 1e-9, hl, hw), a, b, t));
  EXPECT_FALSE(drive::overlaps_thick_segment(geo_box(2.0, 2.0 + t + hw + 1e-9, hl, hw), a, b, t));
  // Past the flat end: no cap as a capsule would have.
  EXPECT_FALSE(drive::overlaps_thick_segment(geo_box(4.0 + hl + 1e-9, 2.0, hl, hw), a, b, t));
  EXPECT_TRUE(drive::overlaps_thick_segment(geo_box(4.0 + hl - 1e-9, 2.0, hl, hw), a, b, t));
  // A footprint turned across a diagonal line.
  EXPECT_TRUE(drive::overlaps_thick_segment(geo_rect(5.0, 5.0, std::numbers::pi / 2, hl, hw), {0.0, 0.0},
                                            {10.0, 10.0}, t));
  EXPECT_FALSE(drive::overlaps_thick_segment(geo_rect(5.0, 9.0, std::numbers::pi / 4, hl, hw), {0.0, 0.0},
                                             {10.0, 10.0}, t));
}

TEST(DriveGeometry, ChordBoxesAtABendLeaveTheOuterWedgeOpen) {
  // Two 4 m chords meeting at (0, 0) with a 30 degree bend, as consecutive lane-line pieces.
  const Vec2 p0{-4.0, 0.0};
  const Vec2 p1{0.0, 0.0};
  const Vec2 p2 = 4.0 * drive::unit_vector(std::numbers::pi / 6);
  const double t = 0.0375;
  // A speck just outside the joint on the outer (right) side lies in neither box.
  const OrientedRect speck = geo_box(0.004, -0.036, 0.0005, 0.0005);
  EXPECT_FALSE(drive::overlaps_thick_segment(speck, p0, p1, t));
  EXPECT_FALSE(drive::overlaps_thick_segment(speck, p1, p2, t));
  // On the inner side the boxes overlap each other.
  EXPECT_TRUE(drive::overlap(drive::segment_box(p0, p1, t), drive::segment_box(p1, p2, t)));
}

TEST(DriveGeometry, ARayEntersAtTheNearFace) {
  const OrientedRect r = geo_box(10.0, 0.0, 2.0, 1.0);
  EXPECT_EQ(drive::ray_distance({0.0, 0.0}, {1.0, 0.0}, r), 8.0);
  EXPECT_EQ(drive::ray_distance({20.0, 0.5}, {-1.0, 0.0}, r), 8.0);
  EXPECT_EQ(drive::ray_distance({10.0, -7.0}, {0.0, 1.0}, r), 6.0);
  // Grazing the closed edge counts; a hair beside it does not.
  EXPECT_EQ(drive::ray_distance({0.0, 1.0}, {1.0, 0.0}, r), 8.0);
  EXPECT_EQ(drive::ray_distance({0.0, 1.0 + 1e-12}, {1.0, 0.0}, r), kInf);
  // Away from it, or past it.
  EXPECT_EQ(drive::ray_distance({0.0, 0.0}, {-1.0, 0.0}, r), kInf);
  EXPECT_EQ(drive::ray_distance({0.0, 0.0}, {0.0, 1.0}, r), kInf);
}

TEST(DriveGeometry, ARayFromInsideIsAtDistanceZero) {
  EXPECT_EQ(drive::ray_distance({9.0, 0.5}, {0.6, 0.8}, geo_box(10.0, 0.0, 2.0, 1.0)), 0.0);
}

TEST(DriveGeometry, ARayMeetsATurnedSquareAtItsCorner) {
  const OrientedRect r = geo_rect(5.0, 0.0, std::numbers::pi / 4, 1.0, 1.0);
  EXPECT_NEAR(drive::ray_distance({0.0, 0.0}, {1.0, 0.0}, r), 5.0 - std::sqrt(2.0), 1e-14);
  // Into its lower-left face, the line x + y = 5 - sqrt(2), from below.
  EXPECT_NEAR(drive::ray_distance({4.0, -5.0}, {0.0, 1.0}, r), 6.0 - std::sqrt(2.0), 1e-14);
}

TEST(DriveGeometry, ARayMeetsAThickSegmentOnItsFaceOrItsEnd) {
  const Vec2 a{5.0, -3.0};
  const Vec2 b{5.0, 3.0};
  EXPECT_EQ(drive::ray_thick_segment_distance({0.0, 0.0}, {1.0, 0.0}, a, b, 0.0375), 5.0 - 0.0375);
  EXPECT_EQ(drive::ray_thick_segment_distance({5.0, -10.0}, {0.0, 1.0}, a, b, 0.0375), 7.0);
  EXPECT_EQ(drive::ray_thick_segment_distance({0.0, 3.5}, {1.0, 0.0}, a, b, 0.0375), kInf);
}

}  // namespace
}  // namespace covey::testing
