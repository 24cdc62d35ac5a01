// Conformance of the drive maps with MetaDrive, against two recordings (tests/data/drive/, each
// with its provenance): every lane of the three MARL maps as MetaDrive 0.2.5 builds them (the
// reference lane data, 3 decimals), and MetaDrive HEAD's own lanes, local coordinates, surface
// polygons, closest lanes and shortest paths (full precision). Then what the recordings do not
// show: lanes meet where the graph says, the spawn and destination roads, other parameters, and
// bad parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/envs/drive/maps.h"
#include "tests/test_support.h"

namespace covey::testing {
namespace {

using drive::DriveMap;
using drive::Frame;
using drive::Lane;
using drive::LaneId;
using drive::RoadId;
using drive::Vec2;

const nlohmann::json& drive_maps_reference() {
  static const nlohmann::json data =
      read_json_file(data_path("drive/metadrive_marl_lane_geometry.json"));
  return data;
}

const nlohmann::json& drive_maps_head() {
  static const nlohmann::json data =
      read_json_file(data_path("drive/metadrive_head_lane_samples.json"));
  return data;
}

// The MARL maps at their defaults, in the given frame; the 0.2.5 bottleneck has its solid centre
// line.
DriveMap drive_maps_build(const std::string& name, Frame frame) {
  if (name == "intersection") {
    drive::IntersectionParams p;
    p.frame = frame;
    return drive::build_intersection(p);
  }
  if (name == "roundabout") {
    drive::RoundaboutParams p;
    p.frame = frame;
    return drive::build_roundabout(p);
  }
  drive::BottleneckParams p;
  p.frame = frame;
  p.solid_center_line = frame == Frame::kMetaDrive025;
  return drive::build_bottleneck(p);
}

const std::vector<std::string> kDriveMapNames = {"intersection", "roundabout", "bottleneck"};

std::string drive_maps_lane_label(const DriveMap& map, LaneId id) {
  return map.name + " " + map.network.road_name(map.network.road_of(id)) + "[" +
         std::to_string(map.network.index_in_road(id)) + "]";
}

double drive_maps_angle_gap(double a, double b, double period) {
  const double d = std::fmod(std::fabs(a - b), period);
  return std::min(d, period - d);
}

void drive_maps_expect_near(Vec2 got, const nlohmann::json& want, double tol,
                            const std::string& what) {
  EXPECT_NEAR(got.x, want[0].get<double>(), tol) << what;
  EXPECT_NEAR(got.y, want[1].get<double>(), tol) << what;
}

// The lanes of a map, in graph order, against a recorded list in graph order.
template <typename Check>
void drive_maps_for_each_recorded_lane(const DriveMap& map, const nlohmann::json& lanes,
                                       Check check) {
  const auto& net = map.network;
  ASSERT_EQ(static_cast<size_t>(net.lane_count()), lanes.size())
      << map.name << ": lanes built vs recorded";
  for (LaneId id = 0; id < net.lane_count(); ++id) {
    const nlohmann::json& want = lanes[id];
    const auto& road = net.road(net.road_of(id));
    ASSERT_EQ(net.node_name(road.from), want["road"][0].get<std::string>())
        << drive_maps_lane_label(map, id);
    ASSERT_EQ(net.node_name(road.to), want["road"][1].get<std::string>())
        << drive_maps_lane_label(map, id);
    ASSERT_EQ(net.index_in_road(id), want["idx"].get<int>()) << drive_maps_lane_label(map, id);
    check(net.lane(id), want, drive_maps_lane_label(map, id));
  }
}

// What both reference lane lists record alike: kind, ends, length, line types, an arc's centre
// and radius.
void drive_maps_expect_same_lane(const Lane& lane, const nlohmann::json& want, double tol, const std::string& where) {
  EXPECT_EQ(lane.is_arc(), want["type"] == "arc") << where;
  drive_maps_expect_near(lane.start(), want["start"], tol, where + " start");
  drive_maps_expect_near(lane.end(), want["end"], tol, where + " end");
  EXPECT_NEAR(lane.length(), want["length"].get<double>(), tol) << where;
  EXPECT_EQ(drive::line_type_name(lane.line(drive::kLeft)), want["line_types"][0].get<std::string>()) << where;
  EXPECT_EQ(drive::line_type_name(lane.line(drive::kRight)), want["line_types"][1].get<std::string>()) << where;
  if (!lane.is_arc()) return;
  drive_maps_expect_near(lane.center(), want["center"], tol, where + " center");
  EXPECT_NEAR(lane.radius(), want["radius"].get<double>(), tol) << where;
}

TEST(DriveMaps, EveryLaneMatchesTheReferenceLaneData) {
  const nlohmann::json& maps = drive_maps_reference().at("maps");
  for (const std::string& name : kDriveMapNames) {
    const DriveMap map = drive_maps_build(name, Frame::kMetaDrive025);
    drive_maps_for_each_recorded_lane(
        map, maps.at(name),
        [](const Lane& lane, const nlohmann::json& want, const std::string& where) {
          constexpr double tol = 1e-3;
          drive_maps_expect_same_lane(lane, want, tol, where);
          EXPECT_NEAR(lane.width(), want["width"].get<double>(), tol) << where;
          if (!lane.is_arc()) return;
          const double deg = 180 / std::numbers::pi;
          EXPECT_LT(drive_maps_angle_gap(lane.start_phase() * deg,
                                         want["start_phase_deg"].get<double>(), 360),
                    tol)
              << where;
          EXPECT_LT(drive_maps_angle_gap(lane.end_phase() * deg,
                                         want["end_phase_deg"].get<double>(), 360),
                    tol)
              << where;
          EXPECT_EQ(lane.direction(), want["direction"].get<int>()) << where;
        });
  }
}

TEST(DriveMaps, EveryLaneMatchesMetaDriveHeadToFullPrecision) {
  const nlohmann::json& maps = drive_maps_head().at("maps");
  for (const std::string& name : kDriveMapNames) {
    const DriveMap map = drive_maps_build(name, Frame::kMetaDriveHead);
    drive_maps_for_each_recorded_lane(
        map, maps.at(name).at("lanes"),
        [](const Lane& lane, const nlohmann::json& want, const std::string& where) {
          constexpr double tol = 1e-9;
          drive_maps_expect_same_lane(lane, want, tol, where);
          if (lane.is_arc()) {
            EXPECT_NEAR(lane.start_phase(), want["start_phase"].get<double>(), tol) << where;
            EXPECT_NEAR(lane.end_phase(), want["end_phase"].get<double>(), tol) << where;
            EXPECT_EQ(lane.direction(), want["direction"].get<int>()) << where;
          }
          // [x, y, s, lateral, heading_theta_at(s), position(s, lateral)]: points anywhere near the
          // lane, far beyond its ends and across the arcs' phase jumps included.
          for (const nlohmann::json& sample : want["samples"]) {
            const Vec2 p{sample[0].get<double>(), sample[1].get<double>()};
            const drive::LaneCoordinates c = lane.local_coordinates(p);
            const std::string at =
                where + " at (" + sample[0].dump() + ", " + sample[1].dump() + ")";
            EXPECT_NEAR(c.s, sample[2].get<double>(), tol) << at;
            EXPECT_NEAR(c.lateral, sample[3].get<double>(), tol) << at;
            EXPECT_NEAR(lane.heading_theta_at(c.s), sample[4].get<double>(), tol) << at;
            const Vec2 back = lane.position(c.s, c.lateral);
            EXPECT_NEAR(back.x, sample[5].get<double>(), tol) << at;
            EXPECT_NEAR(back.y, sample[6].get<double>(), tol) << at;
          }
          std::vector<Vec2> polygon;
          lane.surface_polygon(polygon);
          EXPECT_EQ(polygon.size(), want["polygon_points"].get<size_t>()) << where;
          if (want.contains("polygon")) {
            ASSERT_EQ(polygon.size(), want["polygon"].size()) << where;
            for (size_t i = 0; i < polygon.size(); ++i) {
              drive_maps_expect_near(polygon[i], want["polygon"][i], tol,
                                     where + " polygon point " + std::to_string(i));
            }
          }
        });
  }
}

// The two frames' maps are mirror images across y = (lane_num - 1) * lane_width / 2.
TEST(DriveMaps, TheTwoFramesAreMirrorImagesWithTheSameLaneCoordinates) {
  for (const std::string& name : kDriveMapNames) {
    const DriveMap head = drive_maps_build(name, Frame::kMetaDriveHead);
    const DriveMap old = drive_maps_build(name, Frame::kMetaDrive025);
    const double k = (name == "bottleneck" ? 3 : 1) * 3.5;
    const auto mirror = [k](Vec2 p) { return Vec2{p.x, k - p.y}; };
    ASSERT_EQ(head.network.lane_count(), old.network.lane_count());
    for (LaneId id = 0; id < head.network.lane_count(); ++id) {
      const Lane& a = head.network.lane(id);
      const Lane& b = old.network.lane(id);
      const std::string where = drive_maps_lane_label(head, id);
      EXPECT_EQ(head.network.road_name(head.network.road_of(id)),
                old.network.road_name(old.network.road_of(id)));
      for (const double s : {-3.0, 0.0, 0.37 * a.length(), a.length(), a.length() + 2}) {
        for (const double lat : {-2.5, 0.0, 1.25}) {
          const Vec2 pa = a.position(s, lat), pb = mirror(b.position(s, lat));
          EXPECT_NEAR(pa.x, pb.x, 1e-9) << where;
          EXPECT_NEAR(pa.y, pb.y, 1e-9) << where;
          const drive::LaneCoordinates ca = a.local_coordinates(pa),
                                       cb = b.local_coordinates(mirror(pa));
          EXPECT_NEAR(ca.s, cb.s, 1e-9) << where;
          EXPECT_NEAR(ca.lateral, cb.lateral, 1e-9) << where;
        }
        EXPECT_LT(drive_maps_angle_gap(a.heading_theta_at(s), -b.heading_theta_at(s),
                                       2 * std::numbers::pi),
                  1e-9)
            << where;
      }
      EXPECT_EQ(a.bend(), b.bend()) << where;
      EXPECT_EQ(a.direction(), -b.direction()) << where;
    }
  }
}

TEST(DriveMaps, RoutesMatchMetaDriveHeadsShortestPaths) {
  const nlohmann::json& maps = drive_maps_head().at("maps");
  for (const std::string& name : kDriveMapNames) {
    const DriveMap map = drive_maps_build(name, Frame::kMetaDriveHead);
    const auto& net = map.network;
    for (const nlohmann::json& r : maps.at(name).at("routes")) {
      std::vector<drive::NodeId> route;
      ASSERT_TRUE(net.shortest_route(net.find_node(r["start"][0].get<std::string>()),
                                     net.find_node(r["goal"].get<std::string>()), route))
          << name << " " << r.dump();
      std::vector<std::string> names;
      for (const drive::NodeId n : route) names.push_back(net.node_name(n));
      EXPECT_EQ(names, r["route"].get<std::vector<std::string>>()) << name;
    }
  }
}

TEST(DriveMaps, NearestLaneMatchesMetaDriveHeadsClosestLane) {
  const nlohmann::json& maps = drive_maps_head().at("maps");
  for (const std::string& name : kDriveMapNames) {
    const DriveMap map = drive_maps_build(name, Frame::kMetaDriveHead);
    const auto& net = map.network;
    for (const nlohmann::json& q : maps.at(name).at("nearest_lane")) {
      const drive::NearestLane got = net.nearest_lane({q[0].get<double>(), q[1].get<double>()});
      ASSERT_NE(got.lane, drive::kNoId);
      const std::string where = name + " " + q.dump();
      EXPECT_EQ(net.node_name(net.road(net.road_of(got.lane)).from), q[2].get<std::string>())
          << where;
      EXPECT_EQ(net.node_name(net.road(net.road_of(got.lane)).to), q[3].get<std::string>())
          << where;
      EXPECT_EQ(net.index_in_road(got.lane), q[4].get<int>()) << where;
      EXPECT_NEAR(got.distance, q[5].get<double>(), 1e-9) << where;
    }
  }
}

// Between every spawn road and each of its destinations the shortest route is the only one of its
// length, so MetaDrive's hash-dependent choice among equally short paths never matters here.
TEST(DriveMaps, EverySpawnToDestinationRouteIsTheOnlyShortestOne) {
  for (const std::string& name : kDriveMapNames) {
    const DriveMap map = drive_maps_build(name, Frame::kMetaDriveHead);
    const auto& net = map.network;
    for (const drive::SpawnRoad& spawn : map.spawns) {
      const drive::NodeId start = net.road(spawn.road).from;
      // Breadth-first path counts.
      std::vector<int> depth(net.node_count(), -1);
      std::vector<long> paths(net.node_count(), 0);
      std::vector<drive::NodeId> queue = {start};
      depth[start] = 0;
      paths[start] = 1;
      for (size_t head = 0; head < queue.size(); ++head) {
        const drive::NodeId n = queue[head];
        for (const RoadId r : net.roads_from(n)) {
          const drive::NodeId next = net.road(r).to;
          if (depth[next] < 0) {
            depth[next] = depth[n] + 1;
            queue.push_back(next);
          }
          if (depth[next] == depth[n] + 1) paths[next] += paths[n];
        }
      }
      for (const RoadId dest : spawn.destinations) {
        const drive::NodeId goal = net.road(dest).to;
        EXPECT_EQ(paths[goal], 1) << name << " from " << net.road_name(spawn.road) << " to "
                                  << net.node_name(goal);
        std::vector<drive::NodeId> route;
        ASSERT_TRUE(net.shortest_route(start, goal, route));
        // The route's last road is the destination road.
        EXPECT_EQ(net.find_road(route[route.size() - 2], route.back()), dest) << name;
        EXPECT_EQ(route[1], net.road(spawn.road).to)
            << name << ": the route runs along the spawn road";
      }
    }
  }
}

// Every lane of a road that has roads before it starts where a lane of one of those ends, and
// every lane whose end node leads on ends where a lane of a following road starts, in the same
// direction; neighbouring lanes of a road are one width apart.
void drive_maps_expect_connected(const DriveMap& map) {
  const auto& net = map.network;
  const auto meets = [](Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y) < 1e-9; };
  const auto same_heading = [](double a, double b) {
    return drive_maps_angle_gap(a, b, 2 * std::numbers::pi) < 1e-9;
  };
  int joins = 0;
  for (RoadId r = 0; r < net.road_count(); ++r) {
    const auto lanes = net.lanes_of(r);
    for (size_t k = 0; k + 1 < lanes.size(); ++k) {
      for (const double s : {0.0, lanes[k].length()}) {
        const Vec2 beside = lanes[k].position(s, lanes[k].width());
        const Vec2 next = lanes[k + 1].position(s * lanes[k + 1].length() / lanes[k].length(), 0);
        EXPECT_TRUE(meets(beside, next))
            << map.name << " " << net.road_name(r) << " lanes " << k << ", " << k + 1;
      }
    }
    for (LaneId id = net.road(r).first_lane; id < net.road(r).first_lane + net.road(r).lane_count;
         ++id) {
      const Lane& lane = net.lane(id);
      if (!net.successors(r).empty()) {
        bool found = false;
        for (const RoadId next : net.successors(r)) {
          for (const Lane& l : net.lanes_of(next)) {
            if (meets(lane.end(), l.start())) {
              found = true;
              ++joins;
              EXPECT_TRUE(same_heading(lane.heading_theta_at(lane.length()), l.heading_theta_at(0)))
                  << drive_maps_lane_label(map, id) << " turns where it joins "
                  << net.road_name(next);
            }
          }
        }
        EXPECT_TRUE(found) << drive_maps_lane_label(map, id)
                           << " ends where no following lane starts";
      }
      bool has_before = false, found = false;
      for (RoadId before = 0; before < net.road_count(); ++before) {
        if (net.road(before).to != net.road(r).from) continue;
        has_before = true;
        for (const Lane& l : net.lanes_of(before)) found = found || meets(l.end(), lane.start());
      }
      if (has_before) {
        EXPECT_TRUE(found) << drive_maps_lane_label(map, id)
                           << " starts where no lane before it ends";
      }
    }
  }
  EXPECT_GT(joins, net.lane_count() / 2) << map.name;
}

TEST(DriveMaps, LanesMeetExactlyWhereTheGraphSays) {
  for (const std::string& name : kDriveMapNames) {
    for (const Frame frame : {Frame::kMetaDriveHead, Frame::kMetaDrive025}) {
      drive_maps_expect_connected(drive_maps_build(name, frame));
    }
  }
}

std::vector<std::string> drive_maps_road_names(const DriveMap& map,
                                               const std::vector<RoadId>& roads) {
  std::vector<std::string> names;
  for (const RoadId r : roads) names.push_back(map.network.road_name(r));
  return names;
}

TEST(DriveMaps, SpawnRoadsAndTheirDestinationsAreTheScenarioConfigs) {
  const DriveMap inter = drive::build_intersection();
  ASSERT_EQ(inter.spawns.size(), 4u);
  std::vector<RoadId> spawn_roads;
  for (const auto& s : inter.spawns) spawn_roads.push_back(s.road);
  EXPECT_EQ(drive_maps_road_names(inter, spawn_roads),
            (std::vector<std::string>{"(>>, >>>)", "(-1X0_1_, -1X0_0_)", "(-1X1_1_, -1X1_0_)",
                                      "(-1X2_1_, -1X2_0_)"}));
  const std::vector<std::string> exits = {"(->>>, ->>)", "(1X0_0_, 1X0_1_)", "(1X1_0_, 1X1_1_)",
                                          "(1X2_0_, 1X2_1_)"};
  for (const auto& s : inter.spawns) EXPECT_EQ(drive_maps_road_names(inter, s.destinations), exits);

  drive::IntersectionParams one_lane;
  one_lane.lane_num = 1;
  const DriveMap narrow = drive::build_intersection(one_lane);
  EXPECT_EQ(drive_maps_road_names(narrow, narrow.spawns[0].destinations),
            (std::vector<std::string>{"(1X0_0_, 1X0_1_)", "(1X1_0_, 1X1_1_)", "(1X2_0_, 1X2_1_)"}))
      << "no U-turn with one lane";
  EXPECT_EQ(narrow.network.find_road(">>>", "->>>"), drive::kNoId)
      << "no U-turn lanes with one lane";
  EXPECT_NE(inter.network.find_road(">>>", "->>>"), drive::kNoId);

  const DriveMap round = drive::build_roundabout();
  ASSERT_EQ(round.spawns.size(), 4u);
  EXPECT_EQ(round.network.road_name(round.spawns[3].road), "(-1O2_3_, -1O2_2_)");
  EXPECT_EQ(drive_maps_road_names(round, round.spawns[1].destinations),
            (std::vector<std::string>{"(->>>, ->>)", "(1O0_2_, 1O0_3_)", "(1O1_2_, 1O1_3_)",
                                      "(1O2_2_, 1O2_3_)"}));

  const DriveMap neck = drive::build_bottleneck();
  ASSERT_EQ(neck.spawns.size(), 2u);
  EXPECT_EQ(neck.network.road_name(neck.spawns[0].road), "(>>, >>>)");
  EXPECT_EQ(drive_maps_road_names(neck, neck.spawns[0].destinations),
            (std::vector<std::string>{"(2Y0_0_, 2Y0_1_)"}));
  EXPECT_EQ(neck.network.road_name(neck.spawns[1].road), "(-2Y0_1_, -2Y0_0_)");
  EXPECT_EQ(drive_maps_road_names(neck, neck.spawns[1].destinations),
            (std::vector<std::string>{"(->>>, ->>)"}));
  // Straight spawn roads: the entrance's 50 m after its first 10, the exits' 60 m.
  for (const DriveMap* m : {&inter, &round, &neck}) {
    for (size_t i = 0; i < m->spawns.size(); ++i) {
      const Lane& lane = m->network.lanes_of(m->spawns[i].road)[0];
      EXPECT_FALSE(lane.is_arc()) << m->name;
      EXPECT_NEAR(lane.length(), i == 0 ? 50 : 60, 1e-9) << m->name;
    }
  }
}

TEST(DriveMaps, TheBottleneckCentreLineIsBrokenAtHeadAndSolidWhenAsked) {
  drive::BottleneckParams p;
  const DriveMap broken = drive::build_bottleneck(p);
  p.solid_center_line = true;
  const DriveMap solid = drive::build_bottleneck(p);
  for (const char* from : {"1y0_0_", "-1y0_1_"}) {
    const auto& nb = broken.network;
    const auto& ns = solid.network;
    const RoadId rb = nb.find_road(from, from[0] == '-' ? "-1y0_0_" : "1y0_1_");
    const RoadId rs = ns.find_road(from, from[0] == '-' ? "-1y0_0_" : "1y0_1_");
    ASSERT_NE(rb, drive::kNoId);
    EXPECT_EQ(nb.lanes_of(rb)[0].line(drive::kLeft), drive::LineType::kBroken);
    EXPECT_EQ(ns.lanes_of(rs)[0].line(drive::kLeft), drive::LineType::kContinuous);
    EXPECT_EQ(ns.lanes_of(rs)[0].line(drive::kRight), drive::LineType::kSide);
  }
}

TEST(DriveMaps, ExitLengthAndOtherParametersGeneralise) {
  drive::IntersectionParams ip;
  ip.exit_length = 83.5;
  ip.lane_num = 3;
  const DriveMap inter = drive::build_intersection(ip);
  drive_maps_expect_connected(inter);
  const auto& n = inter.network;
  EXPECT_NEAR(n.lanes_of(n.find_road(">>", ">>>"))[2].length(), 73.5, 1e-12);
  EXPECT_NEAR(n.lanes_of(n.find_road("1X1_0_", "1X1_1_"))[0].length(), 83.5, 1e-9);
  EXPECT_EQ(n.lanes_of(n.find_road(">>>", "1X1_0_")).size(), 3u);
  // Straight across: 2 radius + (2 lane_num - 1) widths.
  EXPECT_NEAR(n.lanes_of(n.find_road(">>>", "1X1_0_"))[0].length(), 2 * 10 + 5 * 3.5, 1e-9);

  drive::RoundaboutParams rp;
  rp.exit_length = 40;
  rp.lane_num = 1;
  const DriveMap round = drive::build_roundabout(rp);
  drive_maps_expect_connected(round);
  EXPECT_NEAR(round.network.lanes_of(round.network.find_road("1O1_2_", "1O1_3_"))[0].length(), 40,
              1e-9);
  EXPECT_EQ(
      round.network.lanes_of(round.network.find_road("1O0_1_", "1O1_0_"))[0].line(drive::kRight),
      drive::LineType::kNone);

  drive::BottleneckParams bp;
  bp.exit_length = 70;
  bp.bottle_lane_num = 3;
  bp.neck_lane_num = 2;
  bp.neck_length = 30;
  for (const Frame frame : {Frame::kMetaDriveHead, Frame::kMetaDrive025}) {
    bp.frame = frame;
    const DriveMap neck = drive::build_bottleneck(bp);
    drive_maps_expect_connected(neck);
    const auto& nn = neck.network;
    EXPECT_EQ(nn.lanes_of(nn.find_road("1y0_0_", "1y0_1_")).size(), 2u);
    EXPECT_NEAR(nn.lanes_of(nn.find_road("1y0_0_", "1y0_1_"))[0].length(), 30, 1e-9);
    EXPECT_NEAR(nn.lanes_of(nn.find_road("2Y0_0_", "2Y0_1_"))[0].length(), 70, 1e-9);
    EXPECT_EQ(nn.lanes_of(nn.find_road("2Y0_0_", "2Y0_1_")).size(), 3u);
    EXPECT_NE(nn.find_road(">>>", "1y1_1_"), drive::kNoId);
    EXPECT_EQ(nn.find_road(">>>", "1y1_2_"), drive::kNoId);
  }
}

void drive_maps_expect_input_error(const std::function<void()>& build, const std::string& names) {
  try {
    build();
    ADD_FAILURE() << "no error for " << names;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(DriveMaps, BadParametersAreRejectedNamingTheParameter) {
  drive_maps_expect_input_error([] { drive::build_intersection({.exit_length = 10}); },
                                "exit_length=10");
  drive_maps_expect_input_error([] { drive::build_intersection({.exit_length = NAN}); },
                                "exit_length=nan");
  drive_maps_expect_input_error([] { drive::build_intersection({.lane_num = 0}); }, "lane_num=0");
  drive_maps_expect_input_error([] { drive::build_intersection({.lane_width = -1}); },
                                "lane_width=-1");
  drive_maps_expect_input_error([] { drive::build_intersection({.radius = 0}); }, "radius=0");
  drive_maps_expect_input_error([] { drive::build_intersection({.cell_size = 0}); }, "cell_size=0");
  drive_maps_expect_input_error([] { drive::build_roundabout({.angle = 45}); }, "angle=45");
  drive_maps_expect_input_error([] { drive::build_roundabout({.angle = 95}); }, "angle=95");
  drive_maps_expect_input_error([] { drive::build_roundabout({.inner_radius = -3}); },
                                "inner_radius=-3");
  drive_maps_expect_input_error([] { drive::build_roundabout({.exit_radius = 0}); },
                                "exit_radius=0");
  drive_maps_expect_input_error(
      [] { drive::build_bottleneck({.bottle_lane_num = 2, .neck_lane_num = 2}); },
      "bottle_lane_num=2 must be above neck_lane_num=2");
  drive_maps_expect_input_error([] { drive::build_bottleneck({.neck_lane_num = 0}); },
                                "neck_lane_num=0");
  drive_maps_expect_input_error([] { drive::build_bottleneck({.neck_length = 0}); },
                                "neck_length=0");
  drive_maps_expect_input_error([] { drive::build_bottleneck({.merge_length = -1}); },
                                "merge_length=-1");
}

}  // namespace
}  // namespace covey::testing
