// Navigation on the drive maps (covey/envs/drive/navigation.h): the routes every spawn can ask
// for, localisation and checkpoint updates along a driven route, arrival, and the observation
// values navigation gives (checkpoints, bends, the heading and edge distances).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "covey/envs/drive/maps.h"
#include "covey/envs/drive/navigation.h"

namespace covey::drive {
namespace {

std::vector<std::string> nav_node_names(const RoadNetwork& net, const Route& r) {
  std::vector<std::string> names;
  for (NodeId n : r.nodes) names.push_back(net.node_name(n));
  return names;
}

// Route `destination` of the intersection's west entrance (spawn 0).
struct NavIntersection {
  NavIntersection() : map(build_intersection()), routes(map), navigator(map.network, routes) {}
  int32_t route_to(int32_t destination) const { return routes.index(0, destination); }
  DriveMap map;
  Routes routes;
  Navigator navigator;
};

TEST(DriveNavigation, EverySpawnRoutesToEveryArmAndTheWestEntranceTurnsAsTheMapDoes) {
  NavIntersection x;
  const RoadNetwork& net = x.map.network;
  ASSERT_EQ(x.map.spawns.size(), 4u);
  EXPECT_EQ(x.routes.size(), 16);
  EXPECT_EQ(net.road_name(x.map.spawns[0].road), "(>>, >>>)");
  std::vector<std::vector<std::string>> seen;
  for (int32_t d = 0; d < 4; ++d) seen.push_back(nav_node_names(net, x.routes.route(x.route_to(d))));
  const std::vector<std::vector<std::string>> expected = {
      {">>", ">>>", "1X0_0_", "1X0_1_"},
      {">>", ">>>", "1X1_0_", "1X1_1_"},
      {">>", ">>>", "1X2_0_", "1X2_1_"},
      {">>", ">>>", "->>>", "->>"},
  };
  for (const auto& e : expected) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), e), seen.end()) << "no route " << e[2] << " -> " << e[3];
  }
}

// Drives along the right lane of every road of route r, localising every metre; returns the
// current reference road at each sample and whether arrived() held.
struct Drive {
  std::vector<RoadId> current;
  std::vector<bool> arrived;
  std::vector<LaneId> lane;
};

Drive nav_drive(const NavIntersection& x, int32_t r) {
  const RoadNetwork& net = x.map.network;
  const Route& route = x.routes.route(r);
  const LaneId spawn_lane = net.lane_id(route.roads[0], 1);
  Navigation n = x.navigator.start(r, spawn_lane);
  Drive d;
  for (RoadId road : route.roads) {
    const Lane& lane = net.lane(net.lane_id(road, net.road(road).lane_count - 1));
    for (double s = 0; s < lane.length(); s += 1.0) {
      x.navigator.localize(n, lane.position(s, 0), lane.heading_theta_at(s));
      d.current.push_back(x.navigator.current_road(n));
      d.arrived.push_back(x.navigator.arrived(n, lane.position(s, 0)));
      d.lane.push_back(n.lane);
      EXPECT_TRUE(n.on_lane);
    }
  }
  return d;
}

TEST(DriveNavigation, DrivingARouteMovesTheReferenceRoadAlongItAndArrivesOnlyAtItsEnd) {
  NavIntersection x;
  const RoadNetwork& net = x.map.network;
  for (int32_t dest = 0; dest < 4; ++dest) {
    const int32_t r = x.route_to(dest);
    const Route& route = x.routes.route(r);
    SCOPED_TRACE("route to " + net.node_name(route.nodes.back()));
    const Drive d = nav_drive(x, r);
    // The reference road only moves forward along the route and reaches its last road.
    size_t k = 0;
    for (RoadId current : d.current) {
      while (k < route.roads.size() && route.roads[k] != current) ++k;
      ASSERT_LT(k, route.roads.size()) << net.road_name(current) << " is not next on the route";
    }
    EXPECT_EQ(d.current.back(), route.roads.back());
    // Arrival: only within 5 m of the final lane's end (the last 5 samples of the final road).
    const Lane& final_lane = net.lane(net.lane_id(route.roads.back(), 1));
    const size_t n = d.arrived.size();
    const auto last = static_cast<size_t>(std::ceil(final_lane.length()));
    for (size_t i = 0; i < n; ++i) {
      const double s = static_cast<double>(i + last) - static_cast<double>(n);  // s on the final lane
      if (i + last < n) {
        EXPECT_FALSE(d.arrived[i]) << "sample " << i;
      } else {
        EXPECT_EQ(d.arrived[i], s > final_lane.length() - 5) << "s " << s;
      }
    }
  }
}

TEST(DriveNavigation, CheckpointsLieAtTheRoadsCentreAndBendsReadRightOneLeftZero) {
  NavIntersection x;
  const RoadNetwork& net = x.map.network;
  for (int32_t dest = 0; dest < 4; ++dest) {
    const int32_t r = x.route_to(dest);
    const Route& route = x.routes.route(r);
    const LaneId spawn_lane = net.lane_id(route.roads[0], 0);
    Navigation n = x.navigator.start(r, spawn_lane);
    const Lane& lane = net.lane(spawn_lane);
    // 45 m along the entrance: the first checkpoint (the entrance's end) is 5 m ahead, between
    // the two lanes (1.75 m to the right of lane 0).
    const Vec2 p = lane.position(45, 0);
    x.navigator.localize(n, p, lane.heading_theta_at(45));
    std::array<float, kNavigationSize> f;
    x.navigator.features(n, p, lane.heading_at(45), ProjectionSide::kRight, f);
    EXPECT_NEAR(f[0], (5.0 / 50 + 1) / 2, 1e-6);
    EXPECT_NEAR(f[1], (1.75 / 50 + 1) / 2, 1e-6);
    EXPECT_EQ(f[2], 0.0f);  // a straight road: no radius, direction 0.5, angle 0.5
    EXPECT_EQ(f[3], 0.5f);
    EXPECT_EQ(f[4], 0.5f);
    std::array<float, kNavigationSize> left;
    x.navigator.features(n, p, lane.heading_at(45), ProjectionSide::kLeft, left);
    EXPECT_NEAR(left[1], 1.0f - f[1], 1e-6);
    // The second checkpoint is the junction road's: a right turn reads 1, a left turn 0.
    const Lane& junction = net.lane(net.road(route.roads[1]).first_lane);
    if (junction.is_arc()) {
      EXPECT_EQ(f[8], junction.bend() > 0 ? 1.0f : 0.0f) << net.road_name(route.roads[1]);
      EXPECT_NEAR(f[7], junction.radius() / (60 + 2 * 3.5), 1e-6);
      EXPECT_NEAR(f[9], std::min(1.0, (junction.angle() * 180 / M_PI / 135 + 1) / 2), 1e-6);
    } else {
      EXPECT_EQ(f[8], 0.5f);
    }
  }
  // Destinations follow the spawn roads' order: the U-turn (a left turn, its 180 degrees read
  // as 1), exit 0 (the right turn), exit 1 (straight on), exit 2 (the left turn).
  auto bend_to = [&](int32_t d) { return net.lane(net.road(x.routes.route(x.route_to(d)).roads[1]).first_lane).bend(); };
  EXPECT_EQ(bend_to(0), -1);
  EXPECT_EQ(bend_to(1), 1);
  EXPECT_EQ(bend_to(2), 0);
  EXPECT_EQ(bend_to(3), -1);
}

TEST(DriveNavigation, TheHeadingFeatureIsHalfAlignedAndTheEdgesAreMeasuredFromTheCentreLine) {
  NavIntersection x;
  const RoadNetwork& net = x.map.network;
  const int32_t r = x.route_to(1);
  const RoadId entrance = x.routes.route(r).roads[0];
  Navigation n = x.navigator.start(r, net.lane_id(entrance, 0));
  const Lane& lane0 = net.lane(net.lane_id(entrance, 0));
  const Vec2 p = lane0.position(20, 0);
  const Vec2 f = lane0.heading_at(20);
  EXPECT_NEAR(x.navigator.heading_feature(n, p, f), 0.5, 1e-12);
  // Turned 30 degrees toward the right (clockwise in HEAD's right-handed frame).
  const double a = -M_PI / 6;
  const Vec2 turned = {f.x * std::cos(a) - f.y * std::sin(a), f.x * std::sin(a) + f.y * std::cos(a)};
  EXPECT_NEAR(x.navigator.heading_feature(n, p, turned), 0.5 + 0.5 * std::sin(M_PI / 6), 1e-12);
  const auto lr = x.navigator.left_right(n, p);
  EXPECT_NEAR(lr[0], 1.75, 1e-12);
  EXPECT_NEAR(lr[1], 5.25, 1e-12);
}

}  // namespace
}  // namespace covey::drive
