// The drive family's grids against brute force: the vehicle grid's radius query and its overlap
// pairs, the static grid's bounds query, footprint contacts and ray walk, on random scenes that
// include positions off the map, masks and repeated rebuilds.
#include "covey/envs/drive/spatial_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "covey/core/random.h"
#include "covey/envs/drive/contacts.h"

namespace covey::testing {
namespace {

using drive::Aabb;
using drive::OrientedRect;
using drive::Vec2;


OrientedRect grid_random_rect(FastRandom& random, double spread, double max_half) {
  return OrientedRect::from_heading(
      {random.uniform(-spread, spread), random.uniform(-spread, spread)}, random.uniform(-std::numbers::pi, std::numbers::pi),
      random.uniform(0.01, max_half), random.uniform(0.01, max_half / 2));
}

std::vector<int32_t> grid_sorted(std::vector<int32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(DriveGrid, VehicleQueryReturnsExactlyTheCentresWithinTheRadius) {
  FastRandom random(3);
  drive::VehicleGrid grid({{-75.0, -75.0}, {75.0, 75.0}}, 10.0, 64);
  std::vector<OrientedRect> rects;
  std::vector<uint8_t> present;
  std::vector<int32_t> found(64);
  int nonempty = 0;
  for (int scene = 0; scene < 500; ++scene) {
    const int n = static_cast<int>(random.integer_below(65));
    rects.clear();
    present.clear();
    // Some centres lie off the map; they count in its border cells.
    for (int i = 0; i < n; ++i) {
      rects.push_back(grid_random_rect(random, 90.0, 3.0));
      present.push_back(random.next_double() < 0.85);
    }
    const bool masked = scene % 2 == 1;
    grid.rebuild(rects, masked ? std::span<const uint8_t>(present) : std::span<const uint8_t>());
    for (int q = 0; q < 10; ++q) {
      const Vec2 p{random.uniform(-100, 100), random.uniform(-100, 100)};
      const double r = random.uniform(0.0, 60.0);
      const int count = grid.query_within(p, r, found.data(), static_cast<int>(found.size()));
      ASSERT_LE(count, 64);
      std::vector<int32_t> expected;
      for (int32_t i = 0; i < n; ++i) {
        if ((!masked || present[i]) && drive::norm2(rects[i].centre - p) <= r * r)
          expected.push_back(i);
      }
      ASSERT_EQ(grid_sorted({found.begin(), found.begin() + count}), expected) << "scene " << scene;
      nonempty += !expected.empty();
    }
  }
  EXPECT_GT(nonempty, 2000);
}

TEST(DriveGrid, VehicleQueryStopsWritingAtTheCapacityButCountsAll) {
  drive::VehicleGrid grid({{0.0, 0.0}, {10.0, 10.0}}, 5.0, 8);
  const std::vector<OrientedRect> rects(5, OrientedRect{{1.0, 1.0}, {1.0, 0.0}, 2.0, 1.0});
  grid.rebuild(rects);
  int32_t out[2] = {-1, -1};
  EXPECT_EQ(grid.query_within({1.0, 1.0}, 0.5, out, 2), 5);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 1);
  EXPECT_EQ(grid.binned().size(), 5u);
  EXPECT_DOUBLE_EQ(grid.max_bounding_radius(), std::sqrt(5.0));
}

TEST(DriveGrid, BadGridsAndOverfullRebuildsAreRefused) {
  EXPECT_THROW(drive::VehicleGrid({{0.0, 0.0}, {10.0, 10.0}}, 0.0, 4), std::invalid_argument);
  EXPECT_THROW(drive::VehicleGrid({{0.0, 0.0}, {-1.0, 10.0}}, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(drive::VehicleGrid({{0.0, 0.0}, {1e9, 1e9}}, 1.0, 4), std::invalid_argument);
  drive::VehicleGrid grid({{0.0, 0.0}, {10.0, 10.0}}, 1.0, 2);
  const std::vector<OrientedRect> three(3);
  EXPECT_THROW(grid.rebuild(three), std::invalid_argument);
  const std::vector<uint8_t> short_mask(1, 1);
  EXPECT_THROW(grid.rebuild(std::span(three).first(2), short_mask), std::invalid_argument);
  EXPECT_THROW(drive::StaticBoxGrid({OrientedRect{}}, {}, 1.0), std::invalid_argument);
}

TEST(DriveGrid, OverlapPairsThroughTheGridEqualTheBruteForcePairs) {
  FastRandom random(5);
  drive::VehicleGrid grid({{-20.0, -20.0}, {20.0, 20.0}}, 5.0, 40);
  std::vector<drive::RectPair> pairs(800);
  std::vector<drive::RectPair> expected(800);
  int total = 0;
  for (int scene = 0; scene < 1000; ++scene) {
    const int n = 1 + static_cast<int>(random.integer_below(40));
    std::vector<OrientedRect> rects;
    std::vector<uint8_t> present;
    for (int i = 0; i < n; ++i) {
      // Dense, with a few long boxes, so that many pairs touch.
      rects.push_back(grid_random_rect(random, 22.0, random.next_double() < 0.1 ? 8.0 : 2.5));
      present.push_back(random.next_double() < 0.9);
    }
    grid.rebuild(rects, present);
    const int count = drive::overlapping_pairs(grid, rects, pairs.data(), 800);
    const int want = drive::overlapping_pairs_brute_force(rects, present, expected.data(), 800);
    ASSERT_EQ(count, want) << "scene " << scene;
    std::sort(pairs.begin(), pairs.begin() + count, [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second < b.second;
    });
    for (int k = 0; k < count; ++k) {
      ASSERT_EQ(pairs[k].first, expected[k].first);
      ASSERT_EQ(pairs[k].second, expected[k].second);
    }
    total += count;
  }
  EXPECT_GT(total, 2000);
}

// A random map of line-like boxes: chords 0.5 to 4 m long, 0.075 m thick, with random tags.
drive::StaticBoxGrid grid_random_lines(FastRandom& random, int count, double spread) {
  std::vector<OrientedRect> boxes;
  std::vector<uint32_t> tags;
  for (int i = 0; i < count; ++i) {
    const Vec2 a{random.uniform(-spread, spread), random.uniform(-spread, spread)};
    const Vec2 b = a + random.uniform(0.5, 4.0) * drive::unit_vector(random.uniform(-std::numbers::pi, std::numbers::pi));
    // Some boxes are wide, as sidewalk pieces are.
    boxes.push_back(drive::segment_box(a, b, random.next_double() < 0.1 ? 1.5 : 0.0375));
    tags.push_back(1u << random.integer_below(4));
  }
  return drive::StaticBoxGrid(std::move(boxes), std::move(tags), 8.0);
}

TEST(DriveGrid, StaticBoundsQueryReturnsEachOverlappingBoxOnce) {
  FastRandom random(9);
  const drive::StaticBoxGrid lines = grid_random_lines(random, 600, 60.0);
  std::vector<int32_t> found(600);
  for (int q = 0; q < 2000; ++q) {
    const Vec2 c{random.uniform(-80, 80), random.uniform(-80, 80)};
    const Vec2 half{random.uniform(0, 12), random.uniform(0, 12)};
    const Aabb box{c - half, c + half};
    const uint32_t mask = static_cast<uint32_t>(random.integer_below(16));
    const int count = lines.query(box, mask, found.data(), 600);
    std::vector<int32_t> expected;
    for (int32_t i = 0; i < lines.size(); ++i) {
      if ((lines.tag(i) & mask) != 0 && drive::overlap(lines.padded_bounds(i), box))
        expected.push_back(i);
    }
    const std::vector<int32_t> got(found.begin(), found.begin() + count);
    ASSERT_EQ(grid_sorted(got), expected) << "query " << q;  // sorted equal: no repeats either
  }
}

TEST(DriveGrid, FootprintContactsEqualTheBruteForceTags) {
  FastRandom random(11);
  const drive::StaticBoxGrid lines = grid_random_lines(random, 800, 40.0);
  int touching = 0;
  for (int q = 0; q < 5000; ++q) {
    const OrientedRect car =
        OrientedRect::from_heading({random.uniform(-45, 45), random.uniform(-45, 45)},
                                   random.uniform(-std::numbers::pi, std::numbers::pi), 4.515 / 2, 1.852 / 2);
    const uint32_t mask = q % 3 == 0 ? ~0u : static_cast<uint32_t>(random.integer_below(16));
    uint32_t expected = 0;
    for (int i = 0; i < lines.size(); ++i) {
      if (drive::overlap(car, lines.box(i))) expected |= lines.tag(i) & mask;
    }
    ASSERT_EQ(lines.touched_tags(car, mask), expected) << "query " << q;
    touching += expected != 0;
  }
  EXPECT_GT(touching, 500);
}

TEST(DriveGrid, StaticRayWalkFindsTheBruteForceNearestBox) {
  FastRandom random(13);
  // Dense enough that a ray often passes boxes in several cells before its nearest hit.
  const drive::StaticBoxGrid lines = grid_random_lines(random, 2500, 60.0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int hits = 0;
  for (int q = 0; q < 8000; ++q) {
    // Origins on and off the map; axis-parallel directions and ones through cell corners too.
    Vec2 o{random.uniform(-90, 90), random.uniform(-90, 90)};
    Vec2 dir = drive::unit_vector(random.uniform(-std::numbers::pi, std::numbers::pi));
    if (q % 7 == 0)
      dir = drive::unit_vector(std::numbers::pi / 2 * static_cast<double>(random.integer_below(4)));
    if (q % 11 == 0)
      dir = drive::unit_vector(std::numbers::pi / 4 + std::numbers::pi / 2 * static_cast<double>(random.integer_below(4)));
    if (q % 13 == 0) {
      // Diagonally through grid corners, from a point before one.
      const drive::GridLayout& g = lines.layout();
      const Vec2 corner = g.lo + g.cell * Vec2{static_cast<double>(random.integer_below(g.nx)),
                                               static_cast<double>(random.integer_below(g.ny))};
      dir = drive::unit_vector(std::numbers::pi / 4 + std::numbers::pi / 2 * static_cast<double>(random.integer_below(4)));
      o = corner - random.uniform(0.0, 20.0) * dir;
    }
    const double range = random.uniform(1.0, 80.0);
    const uint32_t mask = 1u + static_cast<uint32_t>(random.integer_below(15));
    double expected = kInf;
    for (int i = 0; i < lines.size(); ++i) {
      if ((lines.tag(i) & mask) != 0)
        expected = std::min(expected, drive::ray_distance(o, dir, lines.box(i)));
    }
    if (expected > range) expected = kInf;
    ASSERT_EQ(lines.ray_distance(o, dir, range, mask), expected) << "query " << q;
    hits += expected != kInf;
  }
  EXPECT_GT(hits, 3000);
}

TEST(DriveGrid, AnEmptyStaticGridAnswersNothing) {
  const drive::StaticBoxGrid none({}, {}, 5.0);
  EXPECT_EQ(none.touched_tags(OrientedRect{{0, 0}, {1, 0}, 2, 1}, ~0u), 0u);
  EXPECT_EQ(none.ray_distance({0, 0}, {1, 0}, 50.0, ~0u), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace covey::testing
