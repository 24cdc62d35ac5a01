// The maps of MetaDrive's multi-agent scenarios (envs/marl_envs: marl_intersection,
// marl_inout_roundabout, marl_bottleneck), built procedurally as its PG blocks build them: a
// FirstPGBlock (road ">" -> ">>" of 10 m, then ">>" -> ">>>" up to exit_length, each with its
// opposite road), then an InterSection, a Roundabout, or a Merge and a Split. Node names, lane
// order, line types and every coordinate are MetaDrive's, in exact doubles (lanes meet end to
// start to rounding), for either world frame (lane.h): Frame::kMetaDriveHead, MetaDrive HEAD's
// right-handed map, or Frame::kMetaDrive025, its mirror image as MetaDrive 0.2.5 builds it, with
// the entrance's lane 0 on y = 0 (HEAD puts the entrance's last lane there), which is the frame of
// the reference lane data. A point (x, y) of one frame is (x, (lane_num - 1) * lane_width - y) in
// the other, lane_num being the entrance's.
//
// Each map comes with its spawn roads (the scenario config's spawn_roads, in its order) and, per
// spawn road, the roads a vehicle spawned there may be sent to: a vehicle's destination node is
// the end node of one of them (MetaDrive's navigation routes to that node; shortest_route's last
// road is then that road). Intersection and roundabout: any of the four arms' outbound roads, the
// spawn arm's own included (a U-turn; the intersection drops it when lane_num < 2, as its spawn
// manager does); bottleneck: the far end's outbound road, or back to the entrance's.
//
// What generalises: exit_length (any length above the 10 m entrance), lane_num, lane_width and
// the grid's cell_size everywhere; the intersection's radius; the roundabout's exit_radius,
// inner_radius and angle; the bottleneck's lane counts, neck and merge lengths and centre line.
// Fixed at the MARL maps' values: the intersection keeps every arm's lane count (MetaDrive samples
// change_lane_num = 0 for random_seed 1), a 90 degree crossing, and U-turns exactly when
// lane_num > 1 (as marl_intersection enables them).
#pragma once

#include <string>
#include <vector>

#include "covey/envs/drive/road_network.h"

namespace covey::drive {

inline constexpr double kEntranceLength = 10;  // FirstPGBlock.ENTRANCE_LENGTH: road ">" -> ">>"

struct SpawnRoad {
  RoadId road = kNoId;
  std::vector<RoadId> destinations;
};

struct DriveMap {
  std::string name;  // "intersection", "roundabout", "bottleneck"
  RoadNetwork network;
  std::vector<SpawnRoad> spawns;
};

struct IntersectionParams {
  double exit_length = 60;  // the entrance (10 m + the rest) and each exit arm
  int lane_num = 2;         // lanes per direction on every arm
  double lane_width = 3.5;
  double radius = 10;  // the right turn's inner radius (InterSection's sampled radius)
  Frame frame = Frame::kMetaDriveHead;
  double cell_size = 10;  // the spatial grid's cells, metres
};

struct RoundaboutParams {
  double exit_length = 60;
  int lane_num = 2;
  double lane_width = 3.5;
  double exit_radius = 10;   // the entry and exit bends' radius (their right lane)
  double inner_radius = 30;  // the ring's inner radius
  double angle = 70;         // degrees, each entry and exit bend; strictly between 45 and 90
  Frame frame = Frame::kMetaDriveHead;
  double cell_size = 10;
};

struct BottleneckParams {
  double exit_length = 60;   // the entrance and the far end's road
  int bottle_lane_num = 4;   // lanes per direction at both ends
  int neck_lane_num = 1;     // lanes per direction through the neck
  double neck_length = 20;   // the straight neck between merge and split
  double merge_length = 20;  // each merge and split (MetaDrive's constant bottle_len)
  double lane_width = 3.5;
  // The neck's centre line: MetaDrive HEAD samples solid_center_line = 0, a broken line; 0.2.5
  // (and the reference lane data) always draws it continuous, so crossing it ends an episode.
  bool solid_center_line = false;
  Frame frame = Frame::kMetaDriveHead;
  double cell_size = 10;
};

// InputError naming the parameter for values no map can be built from.
DriveMap build_intersection(const IntersectionParams& params = {});
DriveMap build_roundabout(const RoundaboutParams& params = {});
DriveMap build_bottleneck(const BottleneckParams& params = {});

}  // namespace covey::drive
