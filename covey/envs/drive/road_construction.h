// The steps MetaDrive's PG blocks build roads with (pgblock/create_pg_block_utils.py), one function
// each, so that maps.cpp can follow the blocks' code line for line: widen one lane into a road,
// lay the opposite road beside it, extend a straight, bend into a straight, and the S-shaped
// "wave" that moves a lane sideways. Each keeps MetaDrive's arithmetic (which lane is the
// reference, which lateral offsets, which line types land where), including its quirks, so the
// lanes come out as MetaDrive's do; "right" is +lateral, the side of higher lane indices.
#pragma once

#include <string_view>

#include "covey/envs/drive/lane.h"
#include "covey/envs/drive/road_network.h"

namespace covey::drive {

// CreateRoadFrom's line types: the centre line (lane 0's left), the road edge (the last lane's
// right) and the lines between lanes. The defaults are MetaDrive's.
struct RoadLines {
  LineType center = LineType::kContinuous;
  LineType side = LineType::kSide;
  LineType inner = LineType::kBroken;
};

// CreateRoadFrom: road (from, to) of lane_count lanes made from `lane`. With toward_smaller_index,
// `lane` is the road's last lane and the others lie to its left (lateral -width each); otherwise
// it is lane 0 and the others lie to its right. Straight lanes shift, arcs change radius.
void create_road_from(RoadNetworkBuilder& net, const Lane& lane, int lane_count,
                      std::string_view from, std::string_view to, bool toward_smaller_index = true,
                      RoadLines lines = {});

// CreateAdverseRoad: the opposite road -(from, to), as many lanes, mirrored about the positive
// road's left edge (its last lane moved (2n - 1) widths to the left and reversed).
void create_adverse_road(RoadNetworkBuilder& net, std::string_view from, std::string_view to,
                         RoadLines lines = {});

// ExtendStraightLane: a straight lane continuing `lane` for `length` metres.
Lane extend_straight(const Lane& lane, double length, LineType left, LineType right);

// create_bend_straight: an arc of `radius` and `angle` radians leaving straight lane `previous` at
// its end (toward the right or the left), then a straight of straight_length from the arc's end.
struct BendAndStraight {
  Lane bend;
  Lane straight;
};
BendAndStraight bend_then_straight(const Lane& previous, double straight_length, double radius,
                                   double angle, bool right, double width, LineType left_line,
                                   LineType right_line);

// create_wave_lanes: two opposite arcs that move a lane lateral_dist sideways (toward the left,
// or the right) over wave_length, then a straight of last_straight_length.
struct WaveLanes {
  Lane first;
  Lane second;
  Lane straight;
};
WaveLanes wave_lanes(const Lane& previous, double lateral_dist, double wave_length,
                     double last_straight_length, double width, bool toward_left = true);

}  // namespace covey::drive
