// A vehicle's navigation on a drive map, as MetaDrive's NodeNetworkNavigation does it: the route
// from its spawn road to its destination, the reference roads it is on and heads to next, the
// lane it is localised on each step, and what the observation and the reward read from them.
//
// Routes. A vehicle spawned on spawn road k and sent to destination road d follows MetaDrive's
// shortest_path from road k's start node to road d's end node (RoadNetwork::shortest_route). The
// Routes table holds every (spawn road, destination) pair's route, computed once per map, so a
// respawn mid-step allocates nothing.
//
// Navigation state (per vehicle, plain data, saved with the env): the route, the two target
// checkpoint indices t0 <= t1 into its nodes, the current lane, on_lane. The current reference
// road is (nodes[t0], nodes[t0 + 1]); the next one (nodes[t1], nodes[t1 + 1]) unless t0 == t1
// (then there is none: the vehicle is on its final road). localize() runs after every step, in
// MetaDrive's order (_get_current_lane, then _update_target_checkpoints):
//  1. the lanes whose surface holds the vehicle's centre (RoadNetwork::lanes_at; on_lane = some
//     lane does, whatever its direction), keeping those whose heading at the vehicle's s points
//     the vehicle's way (cos > 0), sorted by Lane::distance (ties: lane id order);
//  2. the first of them on the current reference road, else on the next one, else the first; no
//     candidate keeps the last lane;
//  3. if the vehicle is not on its final road, its lane starts at a later checkpoint node
//     (nodes[t1 ..], not the last) and it is within 5 m of that lane's start: that node becomes
//     t0, and t1 = t0 + 1, or t0 again when that is the last road.
// The reference roads changed by step 3 are already what that step's reward and observation use.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "covey/envs/drive/maps.h"

namespace covey::drive {

// MetaDrive's constants (NodeNetworkNavigation, BlockParameterSpace.CURVE).
inline constexpr double kCheckpointUpdateRange = 5;  // CKPT_UPDATE_RANGE, m
inline constexpr double kNaviPointDist = 50;         // NAVI_POINT_DIST, m
inline constexpr double kCurveRadiusMax = 60;        // the curve block's largest radius, m
inline constexpr double kCurveAngleMax = 135;        // the curve block's largest angle, degrees
inline constexpr int kNavigationSize = 10;           // 5 values for each of two checkpoints

struct Route {
  std::vector<NodeId> nodes;  // start node to destination node
  std::vector<RoadId> roads;  // roads[k] runs from nodes[k] to nodes[k + 1]
};

// Every route a map's spawns can ask for: route(spawn, destination) indexes
// DriveMap::spawns[spawn].destinations[destination].
class Routes {
 public:
  explicit Routes(const DriveMap& map);
  int32_t index(int32_t spawn, int32_t destination) const { return offset_[spawn] + destination; }
  const Route& route(int32_t index) const { return routes_[index]; }
  int32_t size() const { return static_cast<int32_t>(routes_.size()); }

 private:
  std::vector<int32_t> offset_;
  std::vector<Route> routes_;
};

struct Navigation {
  int32_t route = -1;
  int32_t t0 = 0, t1 = 1;
  LaneId lane = kNoId;
  bool on_lane = true;
};

// Which physical side navigation values 2 and 7 project on (MetaDrive 0.2.5: the vehicle's right;
// 0.4: its left, from convert_to_local_coordinates).
enum class ProjectionSide : uint8_t { kRight, kLeft };

class Navigator {
 public:
  // std::logic_error for a map whose grid lists more lanes in a cell than localize() holds.
  Navigator(const RoadNetwork& network, const Routes& routes);

  // A vehicle starting on `lane` (of the route's first road) along route `route`.
  Navigation start(int32_t route, LaneId lane) const;
  // Steps 1 to 3 above for a vehicle at `position` heading `heading` (radians).
  void localize(Navigation& n, Vec2 position, double heading) const;

  RoadId current_road(const Navigation& n) const { return route_of(n).roads[n.t0]; }
  // kNoId on the final road.
  RoadId next_road(const Navigation& n) const {
    return n.t0 == n.t1 ? kNoId : route_of(n).roads[n.t1];
  }
  // The final road's last (outermost) lane: where success is judged.
  LaneId final_lane(const Navigation& n) const;
  // The current lane's width and the current reference road's lane count: MetaDrive's
  // get_current_lane_width / get_current_lane_num, which several rules read.
  double lane_width(const Navigation& n) const { return network_.lane(n.lane).width(); }
  int32_t lane_num(const Navigation& n) const { return network_.road(current_road(n)).lane_count; }

  // arrive_destination: within 5 m of the final lane's end (strictly), and laterally between the
  // final lane's right edge and the left edge of a road of lane_num() lanes.
  bool arrived(const Navigation& n, Vec2 position) const;
  // The 10 navigation values for a vehicle at `position` with unit heading `forward`.
  void features(const Navigation& n, Vec2 position, Vec2 forward, ProjectionSide side,
                std::span<float, kNavigationSize> out) const;
  // Distances from the centre to the current reference road's left edge (lane 0's left side,
  // the centre line) and to its right edge (_dist_to_route_left_right).
  std::array<double, 2> left_right(const Navigation& n, Vec2 position) const;
  // heading_diff on the current reference road's last lane: 0.5 + 0.5 * sin of the heading's
  // deviation toward the lane's right, from MetaDrive's cosine with the lane's right normal.
  double heading_feature(const Navigation& n, Vec2 position, Vec2 forward) const;

 private:
  const Route& route_of(const Navigation& n) const { return routes_.route(n.route); }
  const RoadNetwork& network_;
  const Routes& routes_;
};

}  // namespace covey::drive
