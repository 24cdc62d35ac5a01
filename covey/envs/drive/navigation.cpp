#include "covey/envs/drive/navigation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace covey::drive {

namespace {

// The most lanes one grid cell lists on any map built here is far below this; a map that lists
// more is rejected where the navigator is made.
constexpr int32_t kMaxCandidates = 64;

}  // namespace

Routes::Routes(const DriveMap& map) {
  const RoadNetwork& net = map.network;
  for (const SpawnRoad& spawn : map.spawns) {
    offset_.push_back(static_cast<int32_t>(routes_.size()));
    for (RoadId destination : spawn.destinations) {
      Route r;
      const NodeId start = net.road(spawn.road).from, goal = net.road(destination).to;
      if (!net.shortest_route(start, goal, r.nodes) || r.nodes.size() < 2) {
        throw std::logic_error("drive map " + map.name + ": no route from " + net.road_name(spawn.road) +
                               " to " + net.road_name(destination));
      }
      for (size_t k = 0; k + 1 < r.nodes.size(); ++k) r.roads.push_back(net.find_road(r.nodes[k], r.nodes[k + 1]));
      routes_.push_back(std::move(r));
    }
  }
}

Navigator::Navigator(const RoadNetwork& network, const Routes& routes) : network_(network), routes_(routes) {
  if (network_.max_lanes_per_cell() > kMaxCandidates) {
    throw std::logic_error("drive map: a grid cell lists " + std::to_string(network_.max_lanes_per_cell()) +
                           " lanes, more than the navigator's " + std::to_string(kMaxCandidates));
  }
}

Navigation Navigator::start(int32_t route, LaneId lane) const {
  Navigation n;
  n.route = route;
  n.lane = lane;
  // MetaDrive turns a route of one road into [start, end] with both targets on it.
  if (routes_.route(route).roads.size() == 1) n.t1 = 0;
  return n;
}

void Navigator::localize(Navigation& n, Vec2 position, double heading) const {
  std::array<LaneId, kMaxCandidates> hits;
  const int32_t count = network_.lanes_at(position, hits);
  n.on_lane = count > 0;
  struct Candidate {
    double distance;
    LaneId lane;
  };
  std::array<Candidate, kMaxCandidates> candidates;
  int32_t m = 0;
  for (int32_t i = 0; i < count; ++i) {
    const Lane& lane = network_.lane(hits[i]);
    const LaneCoordinates c = lane.local_coordinates(position);
    if (std::cos(lane.heading_theta_at(c.s) - heading) <= 0) continue;
    candidates[m++] = {lane.distance(c), hits[i]};
  }
  // A stable sort by distance over lane id order.
  std::stable_sort(candidates.begin(), candidates.begin() + m,
                   [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  const Route& route = route_of(n);
  auto first_on = [&](RoadId road) -> LaneId {
    for (int32_t i = 0; i < m; ++i) {
      if (network_.road_of(candidates[i].lane) == road) return candidates[i].lane;
    }
    return kNoId;
  };
  LaneId lane = first_on(current_road(n));
  if (lane == kNoId && next_road(n) != kNoId) lane = first_on(next_road(n));
  if (lane == kNoId && m > 0) lane = candidates[0].lane;
  if (lane != kNoId) n.lane = lane;

  // _update_target_checkpoints.
  if (n.t0 == n.t1) return;
  const double s = network_.lane(n.lane).local_coordinates(position).s;
  if (s >= kCheckpointUpdateRange) return;
  const NodeId from = network_.road(network_.road_of(n.lane)).from;
  const auto last = static_cast<int32_t>(route.nodes.size()) - 1;
  for (int32_t k = n.t1; k < last; ++k) {
    if (route.nodes[k] != from) continue;
    n.t0 = k;
    n.t1 = k + 1 == last ? k : k + 1;
    return;
  }
}

LaneId Navigator::final_lane(const Navigation& n) const {
  const Road& road = network_.road(route_of(n).roads.back());
  return road.first_lane + road.lane_count - 1;
}

bool Navigator::arrived(const Navigation& n, Vec2 position) const {
  const Lane& lane = network_.lane(final_lane(n));
  const LaneCoordinates c = lane.local_coordinates(position);
  const double w = lane_width(n);
  return lane.length() - 5 < c.s && c.s < lane.length() + 5 && w / 2 >= c.lateral &&
         c.lateral >= (0.5 - lane_num(n)) * w;
}

void Navigator::features(const Navigation& n, Vec2 position, Vec2 forward, ProjectionSide side,
                         std::span<float, kNavigationSize> out) const {
  const double w = lane_width(n);
  const int32_t lanes = lane_num(n);
  const double middle = (lanes / 2.0 - 0.5) * w;
  // The side the second value projects on: the heading turned toward the vehicle's right, which
  // is clockwise in HEAD's right-handed frame and anticlockwise in 0.2.5's mirror image.
  const bool right_handed = network_.lane(0).frame() == Frame::kMetaDriveHead;
  const Vec2 to_right = right_handed ? Vec2{forward.y, -forward.x} : Vec2{-forward.y, forward.x};
  const Vec2 across = side == ProjectionSide::kRight ? to_right : Vec2{-to_right.x, -to_right.y};
  const RoadId next = next_road(n);
  const RoadId roads[2] = {current_road(n), next == kNoId ? current_road(n) : next};
  for (int k = 0; k < 2; ++k) {
    const Lane& ref = network_.lane(network_.road(roads[k]).first_lane);
    Vec2 v = ref.position(ref.length(), middle) - position;
    const double norm = std::hypot(v.x, v.y);
    if (norm > kNaviPointDist) v = (kNaviPointDist / norm) * v;
    float* o = out.data() + 5 * k;
    o[0] = static_cast<float>(std::clamp((dot(v, forward) / kNaviPointDist + 1) / 2, 0.0, 1.0));
    o[1] = static_cast<float>(std::clamp((dot(v, across) / kNaviPointDist + 1) / 2, 0.0, 1.0));
    double radius = 0, direction = 0, angle = 0;
    if (ref.is_arc()) {
      radius = ref.radius() / (kCurveRadiusMax + lanes * w);
      direction = ref.bend();
      angle = ref.angle() * 180.0 / M_PI;
    }
    o[2] = static_cast<float>(std::clamp(radius, 0.0, 1.0));
    o[3] = static_cast<float>(std::clamp((direction + 1) / 2, 0.0, 1.0));
    o[4] = static_cast<float>(std::clamp((angle / kCurveAngleMax + 1) / 2, 0.0, 1.0));
  }
}

std::array<double, 2> Navigator::left_right(const Navigation& n, Vec2 position) const {
  const Lane& lane0 = network_.lane(network_.road(current_road(n)).first_lane);
  const double w = lane_width(n);
  const double left = lane0.local_coordinates(position).lateral + w / 2;
  return {left, w * lane_num(n) - left};
}

double Navigator::heading_feature(const Navigation& n, Vec2 position, Vec2 forward) const {
  const Road& road = network_.road(current_road(n));
  const Lane& lane = network_.lane(road.first_lane + road.lane_count - 1);
  Vec2 normal;  // the lane's right-hand normal at the vehicle
  if (!lane.is_arc()) {
    normal = lane.lateral_direction();
  } else {
    const Vec2 out = position - lane.center();
    normal = lane.bend() > 0 ? Vec2{-out.x, -out.y} : out;  // a right turn's centre is on the right
  }
  const double norm = std::hypot(normal.x, normal.y);
  if (norm < 1e-6) return 0;
  const double c = dot(forward, normal) / norm;
  return std::clamp(c, -1.0, 1.0) / 2 + 0.5;
}

}  // namespace covey::drive
