#include "covey/envs/drive/maps.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "covey/core/error.h"
#include "covey/envs/drive/road_construction.h"

namespace covey::drive {
namespace {

using Names = std::pair<std::string, std::string>;

// numpy's deg2rad: degrees * (pi / 180).
double deg2rad(double degrees) { return degrees * (std::numbers::pi / 180.0); }

// PGBlock.node: block index, block ID, part, road within the part.
std::string block_node(int block, char id, int part, int road) {
  return std::to_string(block) + id + std::to_string(part) + "_" + std::to_string(road) + "_";
}

Names negated(const Names& road) { return negated_road_names(road.first, road.second); }

// A value as a message shows it: 0.5, 60, 1e-05, nan.
std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void require(bool ok, const std::string& map, const std::string& what) {
  if (!ok) throw InputError("drive/" + map + ": " + what);
}

void check_common(const std::string& map, double exit_length, double lane_width) {
  require(std::isfinite(exit_length) && exit_length > kEntranceLength, map,
          "exit_length=" + number(exit_length) + " must be above the entrance's " +
              number(kEntranceLength) + " m");
  require(std::isfinite(lane_width) && lane_width > 0, map,
          "lane_width=" + number(lane_width) + " must be positive");
}

void check_positive(const std::string& map, const char* name, double value) {
  require(std::isfinite(value) && value > 0, map,
          std::string(name) + "=" + number(value) + " must be positive");
}

// FirstPGBlock: ">" -> ">>" (10 m) and ">>" -> ">>>" (the rest of exit_length), both two-way,
// widened from the entrance's last lane.
void first_block(RoadNetworkBuilder& net, Frame frame, double lane_width, int lane_num,
                 double length) {
  const Vec2 start =
      frame == Frame::kMetaDrive025 ? Vec2{0, lane_width * (lane_num - 1)} : Vec2{0, 0};
  const Lane basic = Lane::straight(frame, start, {start.x + kEntranceLength, start.y}, lane_width,
                                    LineType::kBroken, LineType::kSide);
  create_road_from(net, basic, lane_num, ">", ">>");
  create_adverse_road(net, ">", ">>");
  const Lane next =
      extend_straight(basic, length - kEntranceLength, LineType::kBroken, LineType::kSide);
  create_road_from(net, next, lane_num, ">>", ">>>");
  create_adverse_road(net, ">>", ">>>");
}

RoadId road_id(const RoadNetwork& net, const Names& road) {
  const RoadId id = net.find_road(road.first, road.second);
  if (id == kNoId)
    throw std::logic_error("drive maps: road (" + road.first + ", " + road.second +
                           ") was not built");
  return id;
}

// Spawn roads whose destinations are the negations of all spawn roads (MetaDrive's
// update_destination_for of the intersection and roundabout), without the own one on request.
std::vector<SpawnRoad> arm_spawns(const RoadNetwork& net, const std::vector<Names>& spawn_roads,
                                  bool own_arm) {
  std::vector<SpawnRoad> spawns;
  for (const Names& s : spawn_roads) {
    SpawnRoad spawn{road_id(net, s), {}};
    for (const Names& other : spawn_roads) {
      if (!own_arm && other == s) continue;
      spawn.destinations.push_back(road_id(net, negated(other)));
    }
    spawns.push_back(std::move(spawn));
  }
  return spawns;
}

// ---- InterSection (block 1, "X") ----

struct Intersection {
  RoadNetworkBuilder& net;
  const IntersectionParams& p;
  bool u_turn;

  std::string node(int part, int road) const { return block_node(1, 'X', part, road); }

  // _create_part: left turn, U-turn, straight on and right turn from road `attach`; returns the
  // straight after the right turn, from which the next exit arm is widened.
  Lane part(const std::vector<Lane>& attach_lanes, const Names& attach,
            std::deque<std::string>& ends) {
    const int lane_num = p.lane_num;
    const double w = p.lane_width;
    const RoadLines no_lines{LineType::kNone, LineType::kNone, LineType::kNone};
    const Lane& left_lane = attach_lanes.front();
    const auto left = bend_then_straight(left_lane, p.exit_length, p.radius + lane_num * w,
                                         deg2rad(90), false, w, LineType::kNone, LineType::kNone);
    create_road_from(net, left.bend, lane_num, attach.second, ends[2], false, no_lines);
    if (u_turn) {
      const auto u = bend_then_straight(left_lane, 0.1, w / 2, deg2rad(180), false, w,
                                        LineType::kNone, LineType::kNone);
      create_road_from(net, u.bend, static_cast<int>(attach_lanes.size()), attach.second,
                       negated(attach).first, false, no_lines);
    }
    const double across = 2 * p.radius + (2 * lane_num - 1) * w;
    for (const Lane& l : attach_lanes) {
      net.add_lane(attach.second, ends[1],
                   extend_straight(l, across, LineType::kNone, LineType::kNone));
    }
    auto right = bend_then_straight(attach_lanes.back(), p.exit_length, p.radius, deg2rad(90), true,
                                    w, LineType::kNone, LineType::kSide);
    create_road_from(net, right.bend, lane_num, attach.second, ends[0], true,
                     {LineType::kNone, LineType::kSide, LineType::kNone});
    std::rotate(ends.begin(), ends.begin() + 1, ends.end());
    right.straight.set_lines(LineType::kBroken, LineType::kSide);
    return right.straight;
  }

  void build() {
    Names attach{">>", ">>>"};
    std::vector<Lane> attach_lanes = net.lanes(attach.first, attach.second);
    std::deque<std::string> ends = {node(0, 0), node(1, 0), node(2, 0), negated(attach).first};
    for (int i = 0; i < 4; ++i) {
      const Lane right_lane = part(attach_lanes, attach, ends);
      if (i == 3) break;
      const Names exit{node(i, 0), node(i, 1)};
      create_road_from(net, right_lane, p.lane_num, exit.first, exit.second);
      create_adverse_road(net, exit.first, exit.second);
      attach = negated(exit);
      attach_lanes = net.lanes(attach.first, attach.second);
    }
  }
};

// ---- Roundabout (block 1, "O") ----

struct Roundabout {
  RoadNetworkBuilder& net;
  const RoundaboutParams& p;

  std::string node(int part, int road) const { return block_node(1, 'O', part, road); }

  void set_bend_lines(const Names& road) {
    std::vector<Lane>& lanes = net.lanes(road.first, road.second);
    for (size_t k = 0; k < lanes.size(); ++k) {
      lanes[k].set_lines(LineType::kNone,
                         k + 1 == lanes.size() ? LineType::kSide : LineType::kNone);
    }
  }

  // _create_circular_part: entry bend, ring arc, exit bend and exit arm of part `part`, then the
  // ring arc on to the next part; returns the exit arm.
  Names part(const Names& road, int part) {
    const int n = p.lane_num;
    const double w = p.lane_width;
    const Frame frame = p.frame;
    int road_index = 0;
    const double radius_big = (n * 2 - 1) * w + p.inner_radius;

    Names segment{road.second, node(part, road_index++)};
    const auto entry =
        bend_then_straight(net.lanes(road.first, road.second).back(), 10, p.exit_radius,
                           deg2rad(p.angle), true, w, LineType::kBroken, LineType::kSide);
    create_road_from(net, entry.bend, n, segment.first, segment.second);
    set_bend_lines(segment);

    const Lane tool1 =
        Lane::straight(frame, entry.straight.position(-5, 0), entry.straight.position(0, 0), w,
                       LineType::kBroken, LineType::kBroken);
    const auto ring = bend_then_straight(tool1, 10, radius_big, deg2rad(2 * p.angle - 90), false, w,
                                         LineType::kBroken, LineType::kSide);
    segment = {segment.second, node(part, road_index++)};
    create_road_from(net, ring.bend, n, segment.first, segment.second);

    const Lane tool2 =
        Lane::straight(frame, ring.straight.position(-5, 0), ring.straight.position(0, 0), w,
                       LineType::kBroken, LineType::kBroken);
    const auto leave = bend_then_straight(tool2, p.exit_length, p.exit_radius, deg2rad(p.angle),
                                          true, w, LineType::kBroken, LineType::kSide);
    segment = {segment.second, part < 3 ? node(part, road_index++) : std::string("->>>")};
    create_road_from(net, leave.bend, n, segment.first, segment.second);
    set_bend_lines(segment);

    const Names exit{segment.second, node(part, road_index++)};
    if (part < 3) create_road_from(net, leave.straight, n, exit.first, exit.second);

    const Names between{node(part, 1), node((part + 1) % 4, 0)};
    const Lane tool3 =
        Lane::straight(frame, ring.straight.position(-6, 0), ring.straight.position(0, 0), w,
                       LineType::kBroken, LineType::kBroken);
    const double beneath = (n * 2 - 1) * w / 2 + p.exit_radius;
    const double radius_between = beneath / std::cos(deg2rad(p.angle)) - p.exit_radius;
    const auto link = bend_then_straight(tool3, 5, radius_between, deg2rad(180 - 2 * p.angle),
                                         false, w, LineType::kBroken, LineType::kSide);
    create_road_from(net, link.bend, n, between.first, between.second);
    std::vector<Lane>& lanes = net.lanes(between.first, between.second);
    for (size_t k = 0; k < lanes.size(); ++k) {
      if (k == 0) {
        lanes[k].set_lines(LineType::kContinuous, n > 1 ? LineType::kBroken : LineType::kNone);
      } else {
        lanes[k].set_lines(LineType::kBroken, LineType::kBroken);
      }
    }
    return exit;
  }

  void build() {
    Names attach{">>", ">>>"};
    for (int i = 0; i < 4; ++i) {
      const Names exit = part(attach, i);
      if (i == 3) break;
      create_adverse_road(net, exit.first, exit.second);
      attach = negated(exit);
    }
  }
};

// ---- Merge (block 1, "y") and Split (block 2, "Y") ----

struct Bottleneck {
  RoadNetworkBuilder& net;
  const BottleneckParams& p;

  LineType center() const {
    return p.solid_center_line ? LineType::kContinuous : LineType::kBroken;
  }

  void merge() {
    const double w = p.lane_width;
    const int changed = p.bottle_lane_num - p.neck_lane_num;
    const int straight_num = std::max(1, p.bottle_lane_num - changed);
    const int circular_num = p.bottle_lane_num - straight_num;
    const std::vector<Lane> positive = net.lanes(">>", ">>>");
    const std::string neck_start = block_node(1, 'y', 0, 0), neck_end = block_node(1, 'y', 0, 1);

    Lane ref = extend_straight(positive[straight_num - 1], p.merge_length, LineType::kNone,
                               LineType::kNone);
    const RoadLines approach{center(), circular_num == 0 ? LineType::kSide : LineType::kNone,
                             LineType::kNone};
    create_road_from(net, ref, straight_num, ">>>", neck_start, true, approach);
    create_adverse_road(net, ">>>", neck_start, approach);
    ref = extend_straight(ref, p.neck_length, LineType::kNone, LineType::kNone);
    const RoadLines neck{center(), LineType::kSide, LineType::kBroken};
    create_road_from(net, ref, straight_num, neck_start, neck_end, true, neck);
    create_adverse_road(net, neck_start, neck_end, neck);

    const Names back_neck = negated({neck_start, neck_end});
    for (int index = 1; index + straight_num <= p.bottle_lane_num; ++index) {
      const Lane& lane = positive[straight_num + index - 1];
      const double lateral = index * w / 2;
      const std::string inner = block_node(1, 'y', 1, index);
      const RoadLines wave{LineType::kNone,
                           index == circular_num ? LineType::kSide : LineType::kNone,
                           LineType::kNone};
      const auto in = wave_lanes(lane, lateral, p.merge_length, 5, w);
      create_road_from(net, in.first, 1, ">>>", inner, true, wave);
      create_road_from(net, in.second, 1, inner, neck_start, true, wave);
      const Lane back_lane = net.lanes(back_neck.first, back_neck.second).back();
      const auto out = wave_lanes(back_lane, lateral, p.merge_length, 5, w, false);
      const Names road_2 = negated({inner, neck_start}), road_1 = negated({">>>", inner});
      create_road_from(net, out.first, 1, road_2.first, road_2.second, true, wave);
      create_road_from(net, out.second, 1, road_1.first, road_1.second, true, wave);
    }
  }

  void split() {
    const double w = p.lane_width;
    const std::string start = block_node(1, 'y', 0, 1);
    const std::string wide_start = block_node(2, 'Y', 0, 0), wide_end = block_node(2, 'Y', 0, 1);
    const std::vector<Lane> positive = net.lanes(block_node(1, 'y', 0, 0), start);
    const int straight_num = static_cast<int>(positive.size());
    const int circular_num = p.bottle_lane_num - p.neck_lane_num;
    const int total = straight_num + circular_num;

    const Lane ref = extend_straight(positive[straight_num - 1], p.merge_length, LineType::kNone,
                                     LineType::kNone);
    const RoadLines approach{center(), LineType::kNone, LineType::kNone};
    create_road_from(net, ref, straight_num, start, wide_start, true, approach);
    create_adverse_road(net, start, wide_start, approach);

    Lane socket_ref = positive.back();
    for (int index = 1; index <= circular_num; ++index) {
      const std::string inner = block_node(2, 'Y', 1, index);
      const RoadLines wave{LineType::kNone,
                           index == circular_num ? LineType::kSide : LineType::kNone,
                           LineType::kNone};
      const auto out =
          wave_lanes(positive.back(), index * w / 2, p.merge_length, p.exit_length, w, false);
      if (index == circular_num) socket_ref = out.straight;
      create_road_from(net, out.first, 1, start, inner, true, wave);
      create_road_from(net, out.second, 1, inner, wide_start, true, wave);
    }
    const RoadLines wide{LineType::kContinuous, LineType::kSide, LineType::kBroken};
    create_road_from(net, socket_ref, total, wide_start, wide_end, true, wide);
    create_adverse_road(net, wide_start, wide_end, wide);

    const Names back = negated({wide_start, wide_end});
    const std::vector<Lane> back_lanes = net.lanes(back.first, back.second);
    for (int index = 1; index + straight_num <= static_cast<int>(back_lanes.size()); ++index) {
      const std::string inner = block_node(2, 'Y', 1, index);
      const RoadLines wave{LineType::kNone,
                           index == circular_num ? LineType::kSide : LineType::kNone,
                           LineType::kNone};
      const auto in =
          wave_lanes(back_lanes[straight_num + index - 1], index * w / 2, p.merge_length, 5, w);
      const Names road_1 = negated({inner, wide_start}), road_2 = negated({start, inner});
      create_road_from(net, in.first, 1, road_1.first, road_1.second, true, wave);
      create_road_from(net, in.second, 1, road_2.first, road_2.second, true, wave);
    }
  }
};

}  // namespace

DriveMap build_intersection(const IntersectionParams& p) {
  const std::string map = "intersection";
  check_common(map, p.exit_length, p.lane_width);
  require(p.lane_num >= 1, map, "lane_num=" + std::to_string(p.lane_num) + " must be at least 1");
  check_positive(map, "radius", p.radius);
  RoadNetworkBuilder builder;
  first_block(builder, p.frame, p.lane_width, p.lane_num, p.exit_length);
  Intersection{builder, p, p.lane_num > 1}.build();
  RoadNetwork net(builder, p.cell_size);
  const std::vector<Names> spawn_roads = {{">>", ">>>"},
                                          negated({"1X0_0_", "1X0_1_"}),
                                          negated({"1X1_0_", "1X1_1_"}),
                                          negated({"1X2_0_", "1X2_1_"})};
  std::vector<SpawnRoad> spawns = arm_spawns(net, spawn_roads, p.lane_num > 1);
  return {map, std::move(net), std::move(spawns)};
}

DriveMap build_roundabout(const RoundaboutParams& p) {
  const std::string map = "roundabout";
  check_common(map, p.exit_length, p.lane_width);
  require(p.lane_num >= 1, map, "lane_num=" + std::to_string(p.lane_num) + " must be at least 1");
  check_positive(map, "exit_radius", p.exit_radius);
  check_positive(map, "inner_radius", p.inner_radius);
  require(std::isfinite(p.angle) && p.angle > 45 && p.angle < 90, map,
          "angle=" + number(p.angle) + " must be strictly between 45 and 90 degrees");
  RoadNetworkBuilder builder;
  first_block(builder, p.frame, p.lane_width, p.lane_num, p.exit_length);
  Roundabout{builder, p}.build();
  RoadNetwork net(builder, p.cell_size);
  const std::vector<Names> spawn_roads = {{">>", ">>>"},
                                          negated({"1O0_2_", "1O0_3_"}),
                                          negated({"1O1_2_", "1O1_3_"}),
                                          negated({"1O2_2_", "1O2_3_"})};
  std::vector<SpawnRoad> spawns = arm_spawns(net, spawn_roads, true);
  return {map, std::move(net), std::move(spawns)};
}

DriveMap build_bottleneck(const BottleneckParams& p) {
  const std::string map = "bottleneck";
  check_common(map, p.exit_length, p.lane_width);
  require(p.neck_lane_num >= 1, map,
          "neck_lane_num=" + std::to_string(p.neck_lane_num) + " must be at least 1");
  require(p.bottle_lane_num > p.neck_lane_num, map,
          "bottle_lane_num=" + std::to_string(p.bottle_lane_num) +
              " must be above neck_lane_num=" + std::to_string(p.neck_lane_num));
  check_positive(map, "neck_length", p.neck_length);
  check_positive(map, "merge_length", p.merge_length);
  RoadNetworkBuilder builder;
  first_block(builder, p.frame, p.lane_width, p.bottle_lane_num, p.exit_length);
  Bottleneck bottleneck{builder, p};
  bottleneck.merge();
  bottleneck.split();
  RoadNetwork net(builder, p.cell_size);
  // The navigation's own choice when no destination is given: entrance vehicles go to the last
  // block's exit, vehicles spawned on a negative road back to the first block's.
  const RoadId entrance = road_id(net, {">>", ">>>"});
  const RoadId far_end = road_id(net, negated({"2Y0_0_", "2Y0_1_"}));
  std::vector<SpawnRoad> spawns = {{entrance, {road_id(net, {"2Y0_0_", "2Y0_1_"})}},
                                   {far_end, {road_id(net, negated({">>", ">>>"}))}}};
  return {map, std::move(net), std::move(spawns)};
}

}  // namespace covey::drive
