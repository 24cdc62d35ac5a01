// The drive family's lanes and road network on hand-built lanes and the MARL maps: the lane frame
// both ways (straight lanes, arcs turning either way, phases across +-180 degrees, MetaDrive's
// nearer-end rule), the lane surface as MetaDrive builds it, lines and sidewalks, names and the
// graph, routes, hand-picked points, and the spatial grid against a brute-force scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "covey/core/error.h"
#include "covey/envs/drive/maps.h"

namespace covey::testing {
namespace {

using drive::DriveMap;
using drive::Frame;
using drive::Lane;
using drive::LaneCoordinates;
using drive::LaneId;
using drive::LineType;
using drive::NodeId;
using drive::RoadId;
using drive::Vec2;

constexpr double kDrivePi = std::numbers::pi;

double drive_rn_deg(double d) { return d * kDrivePi / 180; }

void drive_rn_expect_round_trip(const Lane& lane, double s, double lateral,
                                const std::string& what) {
  const Vec2 p = lane.position(s, lateral);
  const LaneCoordinates c = lane.local_coordinates(p);
  EXPECT_NEAR(c.s, s, 1e-9) << what << " s=" << s << " lateral=" << lateral;
  EXPECT_NEAR(c.lateral, lateral, 1e-9) << what << " s=" << s << " lateral=" << lateral;
}

TEST(DriveLane, StraightLaneFrameRoundTripsAndRightIsPositiveLateral) {
  for (const Frame frame : {Frame::kMetaDriveHead, Frame::kMetaDrive025}) {
    const Lane lane =
        Lane::straight(frame, {3, -2}, {3 + 40 * std::cos(2.5), -2 + 40 * std::sin(2.5)}, 3.5,
                       LineType::kContinuous, LineType::kBroken);
    EXPECT_NEAR(lane.length(), 40, 1e-12);
    EXPECT_NEAR(lane.heading_theta_at(7), 2.5, 1e-12);
    for (const double s : {-5.0, 0.0, 12.5, 40.0, 47.0}) {
      for (const double lat : {-6.0, -1.75, 0.0, 0.3, 9.0})
        drive_rn_expect_round_trip(lane, s, lat, "straight");
    }
    // +lateral is the right: clockwise from the heading in HEAD's world, anticlockwise in 0.2.5's.
    const Vec2 right = lane.position(0, 1) - lane.start();
    const Vec2 ahead = lane.heading_at(0);
    const double turn =
        ahead.x * right.y - ahead.y * right.x;  // > 0: right is anticlockwise of ahead
    EXPECT_NEAR(turn, frame == Frame::kMetaDriveHead ? -1 : 1, 1e-12);
    EXPECT_EQ(lane.line(drive::kLeft), LineType::kContinuous);
    EXPECT_DOUBLE_EQ(lane.line_lateral(drive::kLeft), -1.75);
    EXPECT_DOUBLE_EQ(lane.line_lateral(drive::kRight), 1.75);
    EXPECT_EQ(lane.bend(), 0);
  }
}

TEST(DriveLane, ArcLaneFrameRoundTripsInBothDirectionsAndAcrossPlusMinus180) {
  struct Case {
    double start_deg, angle_deg;
    int direction;
  };
  // Phases crossing +180/-180 going up (170 -> 230) and down (-160 -> -220), a U-turn, and plain
  // arcs.
  const Case cases[] = {{170, 60, 1}, {-160, 60, -1}, {90, 180, -1},
                        {-90, 90, 1}, {0, 35, -1},    {179.9, 0.5, 1}};
  for (const Frame frame : {Frame::kMetaDriveHead, Frame::kMetaDrive025}) {
    for (const Case& c : cases) {
      const Lane lane =
          Lane::arc(frame, {10, -4}, 12, drive_rn_deg(c.start_deg), drive_rn_deg(c.angle_deg),
                    c.direction, 3.5, LineType::kNone, LineType::kSide);
      const std::string what = "arc from " + std::to_string(c.start_deg) + " by " +
                               std::to_string(c.angle_deg) + " direction " +
                               std::to_string(c.direction);
      EXPECT_NEAR(lane.length(), 12 * drive_rn_deg(c.angle_deg), 1e-12) << what;
      EXPECT_NEAR(lane.end_phase() - lane.start_phase(), c.direction * drive_rn_deg(c.angle_deg),
                  1e-12)
          << what;
      const double L = lane.length();
      // s from a bit before the start to a bit past the end (while the nearer end is the right
      // one).
      for (const double s : {-3.0, 0.0, 0.25 * L, 0.5 * L, L, L + 3}) {
        for (const double lat : {-5.0, -1.75, 0.0, 1.0, 5.0})
          drive_rn_expect_round_trip(lane, s, lat, what);
      }
      // Heading: the derivative of position along s.
      for (const double s : {0.0, 0.4 * L, L}) {
        const Vec2 a = lane.position(s - 1e-6, 0), b = lane.position(s + 1e-6, 0);
        const double h = std::atan2(b.y - a.y, b.x - a.x);
        const double gap = std::remainder(h - lane.heading_theta_at(s), 2 * kDrivePi);
        EXPECT_NEAR(gap, 0, 1e-6) << what;
      }
      // +lateral is to the right, as on a straight lane, and bend() says which way the arc turns.
      const Vec2 right = lane.position(0.5 * L, 1) - lane.position(0.5 * L, 0);
      const Vec2 ahead = lane.heading_at(0.5 * L);
      const double turn = ahead.x * right.y - ahead.y * right.x;
      EXPECT_NEAR(turn, frame == Frame::kMetaDriveHead ? -1 : 1, 1e-9) << what;
      const double handed = frame == Frame::kMetaDriveHead ? -1 : 1;
      EXPECT_EQ(lane.bend(), c.direction * handed) << what;
      const double r_right =
          std::hypot(lane.position(0.5 * L, 1).x - 10, lane.position(0.5 * L, 1).y + 4);
      EXPECT_NEAR(r_right, lane.bend() > 0 ? 11 : 13, 1e-9)
          << what << ": a right bend's right is inward";
    }
  }
}

// CircularLane.local_coordinates measures s from the end phase nearer the point, so s jumps where
// the point is opposite the arc's middle, and points behind the centre get s far outside [0, L].
TEST(DriveLane, ArcLongitudinalIsMeasuredFromTheNearerEndAndJumpsOppositeTheMiddle) {
  for (const Frame frame : {Frame::kMetaDriveHead, Frame::kMetaDrive025}) {
    const int direction = frame == Frame::kMetaDriveHead ? 1 : -1;  // anticlockwise in HEAD's world
    const double sign = direction;
    const Lane lane = Lane::arc(frame, {0, 0}, 10, 0, kDrivePi / 2, direction, 3.5, LineType::kNone,
                                LineType::kNone);
    const auto at_phase = [&](double deg) {
      return lane.local_coordinates(
          {10 * std::cos(sign * drive_rn_deg(deg)), 10 * std::sin(sign * drive_rn_deg(deg))});
    };
    // 224 degrees is nearer the end (at 90): s = L + 134 degrees of arc; 226 nearer the start: s =
    // -134 degrees.
    EXPECT_NEAR(at_phase(224).s, lane.length() + 10 * drive_rn_deg(134), 1e-9);
    EXPECT_NEAR(at_phase(226).s, -10 * drive_rn_deg(134), 1e-9);
    EXPECT_NEAR(at_phase(100).s, lane.length() + 10 * drive_rn_deg(10), 1e-9);
    EXPECT_NEAR(at_phase(-20).s, -10 * drive_rn_deg(20), 1e-9);
    // Lateral is the radial offset, inward positive for a right bend.
    const LaneCoordinates c = lane.local_coordinates({0, 0});
    EXPECT_NEAR(c.lateral, lane.bend() > 0 ? 10 : -10, 1e-12);
  }
}

TEST(DriveLane, SurfaceIsTheConvexHullOfMetaDrivesPolygonWithEndOverhangs) {
  const Frame frame = Frame::kMetaDriveHead;
  // A straight lane of 30.5 m: its polygon runs to s = 31, the first whole metre past the end.
  const Lane straight =
      Lane::straight(frame, {0, 0}, {30.5, 0}, 3.5, LineType::kBroken, LineType::kSide);
  const auto at = [](const Lane& l, double s, double lat) { return l.position(s, lat); };
  EXPECT_TRUE(straight.surface_contains(at(straight, 30.9, 1.7)));
  EXPECT_FALSE(straight.surface_contains(at(straight, 31.1, 0)));
  EXPECT_TRUE(straight.surface_contains(at(straight, 31.03, 0))) << "within Bullet's 4 cm margin";
  EXPECT_FALSE(straight.surface_contains(at(straight, -0.05, 0)));
  EXPECT_TRUE(straight.surface_contains(at(straight, 10, 1.78)));
  EXPECT_FALSE(straight.surface_contains(at(straight, 10, 1.8)));
  EXPECT_FALSE(straight.on_lane(straight.local_coordinates(at(straight, 30.9, 0))));
  EXPECT_TRUE(straight.on_lane(straight.local_coordinates(at(straight, 30.4, -1.7))));
  // A whole-metre length ends exactly there.
  const Lane sixty =
      Lane::straight(frame, {0, 0}, {0, 60}, 3.5, LineType::kBroken, LineType::kSide);
  EXPECT_FALSE(sixty.surface_contains(at(sixty, 60.05, 0)));
  EXPECT_TRUE(sixty.surface_contains(at(sixty, 60.03, 0)));

  // A right turn of radius 13.5 over 90 degrees (the intersection's lane 0, 21.2 m): the hull
  // fills the bend's inside up to the chord, and reaches past both ends.
  const Lane turn = Lane::arc(frame, {60, -13.5}, 13.5, kDrivePi / 2, kDrivePi / 2, -1, 3.5,
                              LineType::kNone, LineType::kNone);
  ASSERT_EQ(turn.bend(), 1);
  // Toward the arc's middle: 9.5 m from the centre is off the band (inner edge 11.75) but inside
  // the hull (its inner chord passes about 7.35 m from the centre), 5 m is beyond the chord.
  const Vec2 inside = {60 + 6.7, -13.5 + 6.7};
  EXPECT_TRUE(turn.surface_contains(inside));
  EXPECT_FALSE(turn.on_lane(turn.local_coordinates(inside)));
  EXPECT_FALSE(turn.surface_contains({60 + 3.5, -13.5 + 3.5})) << "beyond the chord";
  const Vec2 start_dir = turn.heading_at(0);
  const Vec2 before = turn.start() - 0.9 * start_dir;
  EXPECT_TRUE(turn.surface_contains(before)) << "the polygon's 1 m overhang before the start";
  EXPECT_FALSE(turn.surface_contains(turn.start() - 1.1 * start_dir));
  // The last sample is at s = 22 (0.79 m past the end along the arc), then 1 m along the end
  // tangent.
  const Vec2 last = turn.position(22, 0);
  EXPECT_TRUE(turn.surface_contains(last + 0.9 * turn.heading_at(turn.length())));
  EXPECT_FALSE(turn.surface_contains(last + 1.2 * turn.heading_at(turn.length())));
  std::vector<Vec2> polygon;
  turn.surface_polygon(polygon);
  EXPECT_EQ(polygon.size(), 2u * 23 + 4) << "23 samples a side (s = 0..22) and 4 overhang points";
  for (const Vec2 p : turn.surface_hull()) EXPECT_TRUE(turn.surface_contains(p, 1e-9));
}

TEST(DriveLane, PolylineAndSidewalkFollowMetaDrivesSampling) {
  const Lane lane = Lane::straight(Frame::kMetaDrive025, {0, 0}, {10, 0}, 3.5, LineType::kBroken,
                                   LineType::kSide);
  std::vector<Vec2> points;
  lane.polyline(4, 1.75, points);
  ASSERT_EQ(points.size(), 4u);  // s = 0, 4, 8, then 10
  EXPECT_DOUBLE_EQ(points[2].x, 8);
  EXPECT_DOUBLE_EQ(points[3].x, 10);
  EXPECT_DOUBLE_EQ(points[3].y, 1.75);
  lane.polyline(2, 0, points);
  EXPECT_EQ(points.size(), 6u) << "s = 0..8 by 2, then 10 (no repeat)";
  ASSERT_TRUE(lane.sidewalk_polygon(points));
  ASSERT_EQ(points.size(), 10u);  // s = 0, 3, 6, 9, 12 -> clamped to 10.1, both edges
  EXPECT_DOUBLE_EQ(points[4].x, 10.1);
  EXPECT_DOUBLE_EQ(points[0].y, 1.95);
  EXPECT_DOUBLE_EQ(points[9].y, 3.95);
  const Lane tight =
      Lane::arc(Frame::kMetaDrive025, {0, 0}, 3, 0, 1, 1, 3.5, LineType::kNone, LineType::kSide);
  EXPECT_FALSE(tight.sidewalk_polygon(points))
      << "MetaDrive skips a sidewalk wider than the radius";
}

TEST(DriveLane, BadLanesAreRejected) {
  EXPECT_THROW(
      Lane::straight(Frame::kMetaDriveHead, {1, 1}, {1, 1}, 3.5, LineType::kNone, LineType::kNone),
      InputError);
  EXPECT_THROW(
      Lane::straight(Frame::kMetaDriveHead, {0, 0}, {1, 1}, 0, LineType::kNone, LineType::kNone),
      InputError);
  EXPECT_THROW(
      Lane::arc(Frame::kMetaDriveHead, {0, 0}, -1, 0, 1, 1, 3.5, LineType::kNone, LineType::kNone),
      InputError);
  EXPECT_THROW(
      Lane::arc(Frame::kMetaDriveHead, {0, 0}, 5, 0, 0, 1, 3.5, LineType::kNone, LineType::kNone),
      InputError);
  EXPECT_THROW(
      Lane::arc(Frame::kMetaDriveHead, {0, 0}, 5, 0, 1, 0, 3.5, LineType::kNone, LineType::kNone),
      InputError);
  EXPECT_DOUBLE_EQ(drive::wrap_to_pi(kDrivePi), kDrivePi);
  EXPECT_DOUBLE_EQ(drive::wrap_to_pi(-kDrivePi), kDrivePi);
  EXPECT_NEAR(drive::wrap_to_pi(-3 * kDrivePi / 2), kDrivePi / 2, 1e-15);
}

// ---- the road network ----

TEST(DriveRoadNetwork, NamesNegativeRoadsAndSuccessorsAreMetaDrives) {
  const DriveMap map = drive::build_intersection();
  const auto& net = map.network;
  EXPECT_EQ(drive::negated_road_names(">>", ">>>"),
            (std::pair<std::string, std::string>{"->>>", "->>"}));
  EXPECT_EQ(drive::negated_road_names("-1X0_1_", "-1X0_0_"),
            (std::pair<std::string, std::string>{"1X0_0_", "1X0_1_"}));
  const RoadId entrance = net.find_road(">>", ">>>");
  ASSERT_NE(entrance, drive::kNoId);
  EXPECT_FALSE(net.is_negative(entrance));
  EXPECT_EQ(net.road_name(net.road(entrance).reverse), "(->>>, ->>)");
  EXPECT_TRUE(net.is_negative(net.road(entrance).reverse));
  // Road.__neg__ works on names alone: the straight-on roads of opposite arms negate each other,
  // a U-turn's negation is no road.
  EXPECT_EQ(net.road_name(net.road(net.find_road(">>>", "1X1_0_")).reverse), "(-1X1_0_, ->>>)");
  EXPECT_EQ(drive::negated_road_names(">>>", "->>>"),
            (std::pair<std::string, std::string>{">>>", ">>"}));
  EXPECT_EQ(net.road(net.find_road(">>>", "->>>")).reverse, drive::kNoId);
  EXPECT_TRUE(net.is_negative(net.find_road("-1X0_0_", "->>>")));
  EXPECT_FALSE(net.is_negative(net.find_road("-1X0_0_", "1X2_0_")))
      << "MetaDrive looks at the end node only";
  // Graph order: left turn, U-turn, straight on, right turn.
  std::vector<std::string> next;
  for (const RoadId r : net.successors(entrance)) next.push_back(net.road_name(r));
  EXPECT_EQ(next, (std::vector<std::string>{"(>>>, 1X2_0_)", "(>>>, ->>>)", "(>>>, 1X1_0_)",
                                            "(>>>, 1X0_0_)"}));
  EXPECT_EQ(net.road_count(), 26);
  EXPECT_EQ(net.lane_count(), 52);
  EXPECT_EQ(net.node_name(0), ">");
  EXPECT_EQ(net.find_node("nowhere"), drive::kNoId);
  EXPECT_EQ(net.find_road("nowhere", ">"), drive::kNoId);
  for (LaneId id = 0; id < net.lane_count(); ++id) {
    EXPECT_EQ(net.lane_id(net.road_of(id), net.index_in_road(id)), id);
  }
}

std::vector<std::string> drive_rn_route(const drive::RoadNetwork& net, const std::string& from,
                                        const std::string& to) {
  std::vector<NodeId> route;
  if (!net.shortest_route(net.find_node(from), net.find_node(to), route)) return {};
  std::vector<std::string> names;
  for (const NodeId n : route) names.push_back(net.node_name(n));
  return names;
}

TEST(DriveRoadNetwork, RoutesFromTheWestEntranceToEveryExitAndThroughTheBottleneck) {
  const DriveMap inter = drive::build_intersection();
  const auto& net = inter.network;
  using Names = std::vector<std::string>;
  EXPECT_EQ(drive_rn_route(net, ">>", "1X0_1_"),
            (Names{">>", ">>>", "1X0_0_", "1X0_1_"}));  // right
  EXPECT_EQ(drive_rn_route(net, ">>", "1X1_1_"),
            (Names{">>", ">>>", "1X1_0_", "1X1_1_"}));  // straight
  EXPECT_EQ(drive_rn_route(net, ">>", "1X2_1_"), (Names{">>", ">>>", "1X2_0_", "1X2_1_"}));  // left
  EXPECT_EQ(drive_rn_route(net, ">>", "->>"), (Names{">>", ">>>", "->>>", "->>"}));  // U-turn
  EXPECT_EQ(drive_rn_route(net, "-1X1_1_", "1X0_1_"),
            (Names{"-1X1_1_", "-1X1_0_", "1X0_0_", "1X0_1_"}));
  EXPECT_TRUE(drive_rn_route(net, "1X0_1_", ">>").empty()) << "an exit leads nowhere";
  EXPECT_TRUE(drive_rn_route(net, ">>", ">>").empty());

  const DriveMap neck = drive::build_bottleneck();
  EXPECT_EQ(drive_rn_route(neck.network, ">>", "2Y0_1_"),
            (Names{">>", ">>>", "1y0_0_", "1y0_1_", "2Y0_0_", "2Y0_1_"}));
  EXPECT_EQ(drive_rn_route(neck.network, "-2Y0_1_", "->>"),
            (Names{"-2Y0_1_", "-2Y0_0_", "-1y0_1_", "-1y0_0_", "->>>", "->>"}));
  const DriveMap round = drive::build_roundabout();
  EXPECT_EQ(drive_rn_route(round.network, ">>", "1O1_3_").size(), 8u);
}

std::vector<LaneId> drive_rn_lanes_at(const drive::RoadNetwork& net, Vec2 p) {
  std::vector<LaneId> out(net.max_lanes_per_cell());
  out.resize(net.lanes_at(p, out));
  return out;
}

std::vector<std::string> drive_rn_lane_names(const drive::RoadNetwork& net,
                                             const std::vector<LaneId>& lanes) {
  std::vector<std::string> names;
  for (const LaneId id : lanes)
    names.push_back(net.road_name(net.road_of(id)) + std::to_string(net.index_in_road(id)));
  return names;
}

TEST(DriveRoadNetwork, HandPickedPointsOnLanesSidewalksAndNowhere) {
  drive::IntersectionParams p;
  p.frame = Frame::kMetaDrive025;  // the reference data's frame: entrance lanes at y = 0 and 3.5
  const DriveMap inter = drive::build_intersection(p);
  const auto& net = inter.network;
  // On the entrance, lane 1: one lane.
  EXPECT_EQ(drive_rn_lane_names(net, drive_rn_lanes_at(net, {30, 3.4})),
            (std::vector<std::string>{"(>>, >>>)1"}));
  // Past the entrance's side line (y = 5.25) on the sidewalk (y 5.45 .. 7.45): no lane.
  EXPECT_TRUE(drive_rn_lanes_at(net, {30, 6.5}).empty());
  // In the junction, where the west-east and north-south straight-on lanes 0 cross, several lane
  // surfaces overlap: those two bands and the hulls of turns around them.
  const std::vector<LaneId> crossing = drive_rn_lanes_at(net, {76, -1});
  const auto names = drive_rn_lane_names(net, crossing);
  EXPECT_GE(crossing.size(), 3u);
  for (const char* expected : {"(>>>, 1X1_0_)0", "(-1X0_0_, 1X2_0_)0"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  int bands = 0;
  for (const LaneId id : crossing)
    bands += net.lane(id).on_lane(net.lane(id).local_coordinates({76, -1}));
  EXPECT_GE(bands, 2);
  // Inside the west arm's right turn, 7 m from the turn's centre: off every band and on the
  // sidewalk beyond the turn's side line (radius 8.05 to 6.05), yet inside the outer turn lane's
  // hull, so MetaDrive's ray finds a lane there (its sidewalk check still catches a vehicle).
  const Vec2 corner = {60 + 7 * std::sqrt(0.5), 13.5 - 7 * std::sqrt(0.5)};
  EXPECT_EQ(drive_rn_lane_names(net, drive_rn_lanes_at(net, corner)),
            (std::vector<std::string>{"(>>>, 1X0_0_)1"}));
  const LaneId turn = net.lane_id(net.find_road(">>>", "1X0_0_"), 1);
  EXPECT_FALSE(net.lane(turn).on_lane(net.lane(turn).local_coordinates(corner)));
  EXPECT_FALSE(net.sidewalk(turn).empty());
  // Far outside: nothing, and the nearest lane is still found (MetaDrive's L1-style distance).
  EXPECT_TRUE(drive_rn_lanes_at(net, {-500, 900}).empty());
  const drive::NearestLane far = net.nearest_lane({-30, 1});
  EXPECT_EQ(net.road_name(net.road_of(far.lane)), "(>, >>)");
  EXPECT_EQ(net.index_in_road(far.lane), 0);
  EXPECT_NEAR(far.coordinates.s, -30, 1e-12);
  EXPECT_NEAR(far.coordinates.lateral, 1, 1e-12);
  EXPECT_NEAR(far.distance, 31, 1e-12);
  const drive::NearestLane on = net.nearest_lane({40, -5});
  EXPECT_EQ(net.road_name(net.road_of(on.lane)), "(->>>, ->>)");
  EXPECT_NEAR(on.distance, 1.5, 1e-12);
  EXPECT_EQ(net.nearest_lane({NAN, 0}).lane, drive::kNoId);
}

TEST(DriveRoadNetwork, LinesAreBuiltAsMetaDriveDrawsThem) {
  drive::BottleneckParams p;
  p.solid_center_line = true;
  const DriveMap neck = drive::build_bottleneck(p);
  const auto& net = neck.network;
  const RoadId entrance = net.find_road(">>", ">>>");
  int yellow = 0;
  for (int idx = 0; idx < 4; ++idx) {
    const LaneId id = net.lane_id(entrance, idx);
    bool left = false, right = false;
    for (const drive::LineSegment& seg : net.line_segments(id)) {
      EXPECT_EQ(seg.lane, id);
      (seg.side == drive::kLeft ? left : right) = true;
      EXPECT_EQ(seg.yellow, idx == 0 && seg.side == drive::kLeft);
      yellow += seg.yellow;
      const double len = std::hypot(seg.b.x - seg.a.x, seg.b.y - seg.a.y);
      EXPECT_LE(len, seg.type == LineType::kBroken ? 2 + 1e-9 : 4 + 1e-9);
      EXPECT_EQ(seg.type, net.lane(id).line(seg.side));
    }
    EXPECT_TRUE(left);
    EXPECT_EQ(right, idx == 3) << "only the road's last lane builds its right line";
    EXPECT_EQ(net.sidewalk(id).empty(), idx != 3) << "the side line's sidewalk";
  }
  // 50 m continuous centre line: boxes between samples 4 m apart (13 of them, the last 2 m).
  EXPECT_EQ(yellow, 13);
  // Lane 1's broken left line: 2 m dashes with 2 m gaps over 50 m.
  EXPECT_EQ(net.line_segments(net.lane_id(entrance, 1)).size(), 13u);
  // Junction-free roads of lines kNone build nothing: the merge's wave lanes (left kNone) build
  // only their right line when it is a side line.
  const RoadId wave = net.find_road(">>>", "1y1_3_");
  for (const drive::LineSegment& seg : net.line_segments(net.lane_id(wave, 0)))
    EXPECT_EQ(seg.type, LineType::kSide);
  EXPECT_TRUE(net.line_segments(net.lane_id(net.find_road(">>>", "1y1_1_"), 0)).empty());
  const RoadId neck_road = net.find_road("1y0_0_", "1y0_1_");
  EXPECT_EQ(net.line_segments(net.lane_id(neck_road, 0))[0].type, LineType::kContinuous);
  EXPECT_TRUE(net.line_segments(net.lane_id(neck_road, 0))[0].yellow);
}

TEST(DriveRoadNetwork, ALanesExtentHoldsItsSurfaceLineBoxesAndSidewalk) {
  const DriveMap round = drive::build_roundabout();
  const auto& net = round.network;
  const auto inside = [](const drive::Box& b, Vec2 p, double by) {
    return p.x - by >= b.min.x && p.x + by <= b.max.x && p.y - by >= b.min.y && p.y + by <= b.max.y;
  };
  for (LaneId id = 0; id < net.lane_count(); ++id) {
    const drive::Box& e = net.extent_box(id);
    for (const Vec2 p : net.lane(id).surface_hull())
      EXPECT_TRUE(inside(e, p, drive::kSurfaceMargin));
    for (const drive::LineSegment& seg : net.line_segments(id)) {
      EXPECT_TRUE(inside(e, seg.a, drive::kLineHalfWidth) &&
                  inside(e, seg.b, drive::kLineHalfWidth));
    }
    for (const Vec2 p : net.sidewalk(id)) EXPECT_TRUE(inside(e, p, 0));
  }
}

// Brute force over every lane: what the grid must agree with.
std::vector<LaneId> drive_rn_brute_lanes_at(const drive::RoadNetwork& net, Vec2 p) {
  std::vector<LaneId> out;
  for (LaneId id = 0; id < net.lane_count(); ++id) {
    if (net.lane(id).surface_contains(p)) out.push_back(id);
  }
  return out;
}

// MetaDrive's GraphLookupTable: roads ranked by their lane 0's distance (stable), their lanes in
// index order, then all sorted by distance (stable).
LaneId drive_rn_brute_nearest(const drive::RoadNetwork& net, Vec2 p) {
  std::vector<std::pair<double, RoadId>> roads;
  for (RoadId r = 0; r < net.road_count(); ++r)
    roads.push_back({net.lanes_of(r)[0].distance(p), r});
  std::stable_sort(roads.begin(), roads.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<double, LaneId>> lanes;
  for (const auto& [d0, r] : roads) {
    for (int32_t k = 0; k < net.road(r).lane_count; ++k) {
      lanes.push_back({k == 0 ? d0 : net.lanes_of(r)[k].distance(p), net.lane_id(r, k)});
    }
  }
  std::stable_sort(lanes.begin(), lanes.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return lanes.front().second;
}

TEST(DriveRoadNetwork, SpatialGridAgreesWithABruteForceScan) {
  std::mt19937_64 rng(42);
  for (const double cell : {2.5, 10.0, 37.0}) {
    drive::IntersectionParams ip;
    ip.cell_size = cell;
    drive::RoundaboutParams rp;
    rp.cell_size = cell;
    rp.frame = Frame::kMetaDrive025;
    drive::BottleneckParams bp;
    bp.cell_size = cell;
    for (const DriveMap& map : {drive::build_intersection(ip), drive::build_roundabout(rp),
                                drive::build_bottleneck(bp)}) {
      const auto& net = map.network;
      drive::Box all = net.lane(0).surface_box();
      for (const Lane& l : net.lanes()) {
        all.min = {std::min(all.min.x, l.surface_box().min.x),
                   std::min(all.min.y, l.surface_box().min.y)};
        all.max = {std::max(all.max.x, l.surface_box().max.x),
                   std::max(all.max.y, l.surface_box().max.y)};
      }
      std::uniform_real_distribution<double> ux(all.min.x - 30, all.max.x + 30),
          uy(all.min.y - 30, all.max.y + 30);
      std::vector<LaneId> buffer(net.lane_count());
      int on_some = 0;
      for (int i = 0; i < 4000; ++i) {
        Vec2 p{ux(rng), uy(rng)};
        if (i % 4 == 0) {
          // Points near lane edges and ends, where surfaces begin and end.
          const Lane& l = net.lane(static_cast<LaneId>(rng() % net.lane_count()));
          std::uniform_real_distribution<double> us(-1.5, l.length() + 1.5), ul(-2.0, 2.0);
          p = l.position(us(rng), ul(rng));
        }
        const std::string where = map.name + " cell " + std::to_string(cell) + " at (" +
                                  std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
        const auto got = drive_rn_lanes_at(net, p);
        ASSERT_EQ(got, drive_rn_brute_lanes_at(net, p)) << where;
        on_some += !got.empty();
        const drive::NearestLane nearest = net.nearest_lane(p);
        ASSERT_EQ(nearest.lane, drive_rn_brute_nearest(net, p)) << where;
        EXPECT_DOUBLE_EQ(nearest.distance, net.lane(nearest.lane).distance(p)) << where;
        const double radius = (i % 7) * 1.5;
        const int32_t n = net.lanes_near(p, radius, buffer);
        std::vector<LaneId> near(buffer.begin(), buffer.begin() + n), want;
        for (LaneId id = 0; id < net.lane_count(); ++id) {
          const drive::Box b = net.extent_box(id);
          const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
          const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
          if (std::hypot(dx, dy) <= radius) want.push_back(id);
        }
        ASSERT_EQ(near, want) << where << " radius " << radius;
      }
      EXPECT_GT(on_some, 1000) << map.name;
    }
  }
}

// Ties between equal distances go as MetaDrive's stable sorts send them (maps_test checks the
// nearest lane against MetaDrive's own answers).
TEST(DriveRoadNetwork, NearestLaneBreaksTiesAsMetaDrivesSortsDo) {
  const DriveMap inter = drive::build_intersection();
  const auto& net = inter.network;
  // The start of the junction's lanes from the entrance's lane 0: four lanes at distance 0.
  const Vec2 p = net.lanes_of(net.find_road(">>", ">>>"))[0].end();
  const drive::NearestLane n = net.nearest_lane(p);
  EXPECT_EQ(n.lane, drive_rn_brute_nearest(net, p));
  EXPECT_EQ(net.road_name(net.road_of(n.lane)), "(>>, >>>)")
      << "distance 0, and the first in graph order";
}

TEST(DriveRoadNetwork, BuffersTooSmallAndBadCellSizesAreErrors) {
  const DriveMap inter = drive::build_intersection();
  const auto& net = inter.network;
  std::vector<LaneId> one(1);
  EXPECT_THROW(net.lanes_at({75.25, -1.75}, one), std::length_error);
  EXPECT_THROW(net.lanes_near({75, 0}, 20, one), std::length_error);
  EXPECT_EQ(net.lanes_at({30, 1}, one), 1);
  drive::RoadNetworkBuilder builder;
  builder.add_lane(
      "a", "b",
      Lane::straight(Frame::kMetaDriveHead, {0, 0}, {5, 0}, 3.5, LineType::kNone, LineType::kNone));
  EXPECT_THROW(drive::RoadNetwork(builder, -1), InputError);
  EXPECT_THROW(drive::RoadNetwork(builder, 1e-5), InputError);
  EXPECT_THROW(drive::RoadNetwork(drive::RoadNetworkBuilder{}, 10), InputError);
  EXPECT_THROW(builder.lanes("b", "a"), std::out_of_range);
  const drive::RoadNetwork tiny(builder, 10);
  EXPECT_EQ(tiny.lane_count(), 1);
  EXPECT_EQ(tiny.road(0).reverse, drive::kNoId);
}

}  // namespace
}  // namespace covey::testing
