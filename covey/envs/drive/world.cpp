#include "covey/envs/drive/world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::drive {

namespace {

// MetaDrive's spawn manager (manager/spawn_manager.py).
constexpr double kSlotLength = 8;         // RESPAWN_REGION_LONGITUDE
constexpr double kSlotHalfWidth = 1.5;    // RESPAWN_REGION_LATERAL / 2
constexpr double kLongJitter = 1;         // (MAX_LENGTH 10 - 8) / 2: uniform(1, -1)
constexpr double kLateralJitter = 0.25;   // (3 - MAX_WIDTH 2.5) / 2
constexpr double kMaxSpeedKmh = 80;       // the speed reward's divisor
constexpr double kSteeringDivisor = 60;   // BaseVehicle.MAX_STEERING, on an action in [-1, 1]
constexpr double kEdgeDivisor = 18;       // (MAX_LANE_NUM 3 + 1) * MAX_LANE_WIDTH 4.5
constexpr double kLateralDivisor = 4.5;   // MAX_LANE_WIDTH
constexpr double kYawDivisor = 0.1;       // radians per step at which the yaw feature saturates
constexpr double kStateScale = 150;       // COIN's position scale
constexpr double kStateSpeedScale = 80;   // COIN's velocity scale, km/h
constexpr uint32_t kOutOfRoadTags = kYellowLineTag | kWhiteLineTag | kSidewalkTag;

float clip01(double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); }

DriveMap build_map(const WorldConfig& c) {
  switch (c.scenario) {
    case Scenario::kIntersection: {
      IntersectionParams p;
      p.exit_length = c.exit_length;
      return build_intersection(p);
    }
    case Scenario::kRoundabout: {
      RoundaboutParams p;
      p.exit_length = c.exit_length;
      return build_roundabout(p);
    }
    case Scenario::kBottleneck: {
      BottleneckParams p;
      p.exit_length = c.exit_length;
      // 0.2.5 draws the neck's centre line continuous (crossing it ends the flight), HEAD broken.
      p.solid_center_line = c.version == MetaDriveVersion::kMetaDrive025;
      return build_bottleneck(p);
    }
  }
  throw std::logic_error("drive: unknown scenario");
}

BeamTurn beam_turn(MetaDriveVersion v) {
  return v == MetaDriveVersion::kMetaDriveHead ? kHeadBeamTurn : kV025BeamTurn;
}

}  // namespace

DriveAssets::DriveAssets(const WorldConfig& config) : map(build_map(config)), routes(map) {
  const RoadNetwork& net = map.network;
  const auto per_lane = static_cast<int32_t>(std::floor((config.exit_length - kEntranceLength) / kSlotLength));
  for (size_t k = 0; k < map.spawns.size(); ++k) {
    const Road& road = net.road(map.spawns[k].road);
    for (int32_t lane = 0; lane < road.lane_count; ++lane) {
      for (int32_t j = 0; j < per_lane; ++j) {
        if (j == 0) safe_slots.push_back(static_cast<int32_t>(slots.size()));
        slots.push_back({static_cast<int32_t>(k), road.first_lane + lane, kSlotLength / 2 + kSlotLength * j});
      }
    }
  }
  std::vector<OrientedRect> boxes;
  std::vector<uint32_t> tags;
  for (const LineSegment& line : net.line_segments()) {
    boxes.push_back(segment_box(line.a, line.b, kLineHalfWidth));
    tags.push_back(line.yellow ? kYellowLineTag : line.type == LineType::kBroken ? kBrokenLineTag : kWhiteLineTag);
  }
  // MetaDrive's sidewalk is a mesh over its polygon; each 3 m piece between consecutive samples
  // is taken as the rectangle along its inner edge that covers it.
  for (LaneId lane = 0; lane < net.lane_count(); ++lane) {
    const auto walk = net.sidewalk(lane);
    const size_t n = walk.size() / 2;
    for (size_t i = 0; i + 1 < n; ++i) {
      const Vec2 a = walk[i], b = walk[i + 1], c = walk[2 * n - 2 - i], d = walk[2 * n - 1 - i];
      const Vec2 along = b - a;
      const double length = std::max(norm(along), norm(c - d));
      if (length <= 0) continue;
      OrientedRect r;
      r.centre = 0.25 * (a + b + c + d);
      r.axis = (1 / norm(along)) * along;
      r.half_length = length / 2;
      r.half_width = kSidewalkWidth / 2;
      boxes.push_back(r);
      tags.push_back(kSidewalkTag);
    }
  }
  Box b = net.extent_box(0);
  for (LaneId lane = 1; lane < net.lane_count(); ++lane) {
    const Box& e = net.extent_box(lane);
    b.min = {std::min(b.min.x, e.min.x), std::min(b.min.y, e.min.y)};
    b.max = {std::max(b.max.x, e.max.x), std::max(b.max.y, e.max.y)};
  }
  bounds = {{b.min.x - 10, b.min.y - 10}, {b.max.x + 10, b.max.y + 10}};
  for (int32_t r = 0; r < routes.size(); ++r) {
    const Road& last = net.road(routes.route(r).roads.back());
    const Vec2 end = net.lane(last.first_lane + last.lane_count - 1).end();
    auto same = [&](Vec2 e) { return norm(e - end) < 1e-6; };
    if (std::none_of(destinations.begin(), destinations.end(), same)) destinations.push_back(end);
  }
  lines = std::make_unique<StaticBoxGrid>(std::move(boxes), std::move(tags), 10.0);
}

DriveWorld::DriveWorld(std::shared_ptr<const DriveAssets> assets, const WorldConfig& config)
    : assets_(std::move(assets)),
      config_(config),
      params_(vehicle_params(config.version, config.model)),
      navigator_(assets_->map.network, assets_->routes),
      lidar_(vehicle_lidar_fan(beam_turn(config.version))),
      side_detector_(side_detector_fan(beam_turn(config.version)), kSideDetectorMask),
      lane_line_detector_(lane_line_detector_fan(beam_turn(config.version)), kLaneLineDetectorMask),
      grid_(assets_->bounds, 10.0, config.num_agents + 2) {
  const auto capacity = static_cast<size_t>(config.num_agents + 2);
  pool_.resize(capacity);
  rects_.resize(capacity);
  present_.resize(capacity);
  pairs_.resize(capacity * capacity);
  candidates_.resize(capacity);
  shown_.assign(slots(), -1);
  obs_.assign(static_cast<size_t>(slots()) * obs_size(), 0.0f);
  step_facts_.resize(slots());
  slot_order_.resize(assets_->slots.size());
  if (config.max_neighbours < 0 || config.max_neighbours > 64) {
    throw InputError("max_neighbours=" + std::to_string(config.max_neighbours) + " must be in [0, 64]");
  }
  if (config.num_agents > static_cast<int>(assets_->slots.size())) {
    throw InputError("num_agents=" + std::to_string(config.num_agents) + " is more than the map's " +
                     std::to_string(assets_->slots.size()) + " spawn slots");
  }
}

int DriveWorld::obs_size() const {
  const int ego = config_.scenario == Scenario::kBottleneck ? kBottleneckEgoSize : kEgoSize;
  return ego + kNavigationSize + kLidarBeams + config_.max_neighbours * kNeighbourFeatures;
}

int32_t DriveWorld::free_pool_entry() const {
  // A vehicle that arrived this step has left the world but is still shown: its entry waits.
  for (size_t i = 0; i < pool_.size(); ++i) {
    if (!pool_[i].in_world && std::find(shown_.begin(), shown_.end(), static_cast<int32_t>(i)) == shown_.end()) {
      return static_cast<int32_t>(i);
    }
  }
  throw std::logic_error("drive: the vehicle pool is full");
}

// A vehicle at spawn slot `slot_index`, as agent slot `agent_slot`; returns its pool index.
int32_t DriveWorld::spawn(int32_t slot_index, bool jitter, int32_t agent_slot) {
  const DriveAssets::SpawnSlot& place = assets_->slots[slot_index];
  double s = place.s, lateral = 0;
  if (jitter) {
    s += random_.uniform(kLongJitter, -kLongJitter);
    lateral += random_.uniform(-kLateralJitter, kLateralJitter);
  }
  const auto& destinations = assets_->map.spawns[place.spawn].destinations;
  const auto destination = static_cast<int32_t>(random_.integer_below(static_cast<int64_t>(destinations.size())));
  const Lane& lane = assets_->map.network.lane(place.lane);
  const int32_t index = free_pool_entry();
  Vehicle& v = pool_[index];
  v = Vehicle{};
  const Vec2 p = lane.position(s, lateral);
  v.state.x = p.x;
  v.state.y = p.y;
  v.state.heading = lane.heading_theta_at(s);
  v.nav = navigator_.start(assets_->routes.index(place.spawn, destination), place.lane);
  v.serial = next_serial_++;
  v.slot = agent_slot;
  v.in_world = true;
  v.active = true;
  v.last_position = p;
  v.last_forward = forward(v);
  ++tally_.vehicles;
  return index;
}

void DriveWorld::rebuild_rects() {
  for (size_t i = 0; i < pool_.size(); ++i) {
    present_[i] = pool_[i].in_world ? 1 : 0;
    if (pool_[i].in_world) rects_[i] = footprint_rect(pool_[i].state);
  }
  grid_.rebuild(rects_, present_);
}

void DriveWorld::reset(uint64_t seed) {
  random_.reseed(seed);
  for (Vehicle& v : pool_) v = Vehicle{};
  std::fill(shown_.begin(), shown_.end(), -1);
  std::fill(step_facts_.begin(), step_facts_.end(), VehicleStep{});
  t_ = 0;
  next_serial_ = 0;
  over_ = false;
  tally_ = {};
  // num_agents distinct slots, drawn as a partial Fisher-Yates shuffle; agent k takes the k-th.
  std::vector<int32_t>& order = slot_order_;
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
  for (int k = 0; k < config_.num_agents; ++k) {
    const auto j = k + static_cast<int32_t>(random_.integer_below(static_cast<int64_t>(order.size()) - k));
    std::swap(order[k], order[j]);
  }
  for (int k = 0; k < config_.num_agents; ++k) shown_[k] = spawn(order[k], true, k);
  rebuild_rects();
  for (int k = 0; k < config_.num_agents; ++k) {
    VehicleStep facts;
    localize_and_check(pool_[shown_[k]], facts);
  }
  for (int k = 0; k < config_.num_agents; ++k) observe_vehicle(shown_[k], obs_.data() + static_cast<size_t>(k) * obs_size());
}

void DriveWorld::localize_and_check(Vehicle& v, VehicleStep& facts) {
  navigator_.localize(v.nav, position(v), v.state.heading);
  const uint32_t touched = assets_->lines->touched_tags(footprint_rect(v.state), kOutOfRoadTags);
  facts.out_of_road = !v.nav.on_lane || touched != 0;
}

double DriveWorld::reward(const Vehicle& v, const VehicleStep& facts) const {
  if (facts.arrived) return config_.success_reward;
  if (facts.out_of_road) return -config_.out_of_road_penalty;
  if (facts.crash_vehicle) return -config_.crash_vehicle_penalty;
  const RoadNetwork& net = assets_->map.network;
  const RoadId road = navigator_.current_road(v.nav);
  LaneId ref = v.nav.lane;
  double sign = 1;
  if (net.road_of(ref) != road) {
    ref = net.road(road).first_lane;
    if (net.is_negative(road)) sign = -1;
  }
  if (config_.scenario == Scenario::kBottleneck) sign = 1;
  const Lane& lane = net.lane(ref);
  const double progress = lane.local_coordinates(position(v)).s - lane.local_coordinates(v.last_position).s;
  return config_.driving_reward * progress * sign + config_.speed_reward * (speed_kmh(v.state) / kMaxSpeedKmh) * sign;
}

void DriveWorld::observe_vehicle(int32_t index, float* out) const {
  const Vehicle& v = pool_[index];
  const Vec2 p = position(v), f = forward(v);
  const bool head = config_.version == MetaDriveVersion::kMetaDriveHead;
  const std::array<float, 2>& shown_action = head ? v.action : v.previous_action;
  float* o = out;
  if (config_.scenario == Scenario::kBottleneck) {
    double side[4];
    side_detector_.detect(*assets_->lines, p, f, side);
    for (double x : side) *o++ = static_cast<float>(x);
  } else {
    const auto lr = navigator_.left_right(v.nav, p);
    *o++ = clip01(lr[0] / kEdgeDivisor);
    *o++ = clip01(lr[1] / kEdgeDivisor);
  }
  *o++ = clip01(navigator_.heading_feature(v.nav, p, f));
  *o++ = clip01((speed_kmh(v.state) + 1) / (params_.max_speed_kmh + 1));
  *o++ = clip01((v.action[0] / kSteeringDivisor + 1) / 2);
  *o++ = clip01((shown_action[0] + 1.0) / 2);
  *o++ = clip01((shown_action[1] + 1.0) / 2);
  *o++ = clip01(std::acos(std::clamp(dot(f, v.last_forward), 0.0, 1.0)) / kYawDivisor);
  if (config_.scenario == Scenario::kBottleneck) {
    double lines[4];
    lane_line_detector_.detect(*assets_->lines, p, f, lines);
    for (double x : lines) *o++ = static_cast<float>(x);
  } else {
    const double lateral = assets_->map.network.lane(v.nav.lane).local_coordinates(p).lateral;
    *o++ = clip01(lateral / kLateralDivisor + 0.5);
  }
  navigator_.features(v.nav, p, f, head ? ProjectionSide::kLeft : ProjectionSide::kRight,
                      std::span<float, kNavigationSize>(o, kNavigationSize));
  o += kNavigationSize;
  const int count = grid_.query_within(p, lidar_.query_radius(grid_.max_bounding_radius()),
                                       candidates_.data(), static_cast<int>(candidates_.size()));
  double beams[kLidarBeams];
  lidar_.scan(p, f, rects_, std::span<const int32_t>(candidates_.data(), static_cast<size_t>(count)), index, beams);
  for (double x : beams) *o++ = static_cast<float>(x);
  if (config_.max_neighbours > 0) observe_neighbours(index, o);
}

void DriveWorld::observe_neighbours(int32_t index, float* out) const {
  const Vehicle& v = pool_[index];
  const Vec2 p = position(v), f = forward(v), left = perp(f);
  const double r = config_.neighbour_radius;
  // The nearest active others first (ties: pool order), at most max_neighbours.
  struct Near {
    double d2;
    int32_t i;
  };
  std::array<Near, 64> near;
  int n = 0;
  grid_.for_each_within(p, r, [&](int32_t j) {
    if (j == index || !pool_[j].active || n >= static_cast<int>(near.size())) return;
    near[n++] = {norm2(position(pool_[j]) - p), j};
  });
  std::sort(near.begin(), near.begin() + n, [](const Near& a, const Near& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.i < b.i); });
  const double v_ms = v.state.forward_speed;
  const Vec2 own_velocity = v_ms * f;
  constexpr double kSpeedScale = 80 / 3.6;  // 80 km/h in m/s
  for (int k = 0; k < config_.max_neighbours; ++k) {
    float* o = out + k * kNeighbourFeatures;
    if (k >= n) {
      std::fill_n(o, kNeighbourFeatures, 0.0f);
      continue;
    }
    const Vehicle& e = pool_[near[k].i];
    const Vec2 d = position(e) - p;
    const Vec2 e_forward = forward(e);
    const Vec2 dv = e.state.forward_speed * e_forward - own_velocity;
    o[0] = 1.0f;
    o[1] = static_cast<float>(dot(d, f) / r);
    o[2] = static_cast<float>(dot(d, left) / r);
    o[3] = static_cast<float>(dot(dv, f) / kSpeedScale);
    o[4] = static_cast<float>(dot(dv, left) / kSpeedScale);
    o[5] = static_cast<float>(dot(e_forward, f));
    o[6] = static_cast<float>(dot(e_forward, left));
  }
}

void DriveWorld::step(std::span<const float> actions) {
  ++t_;
  std::fill(step_facts_.begin(), step_facts_.end(), VehicleStep{});
  // 1. Actions of the active vehicles (a vehicle shown finished at the last step is no longer
  // active, so its slot's entry is ignored).
  for (Vehicle& v : pool_) {
    if (!v.in_world || !v.active) continue;
    v.previous_action = v.action;
    v.action = {std::clamp(actions[2 * v.slot], -1.0f, 1.0f), std::clamp(actions[2 * v.slot + 1], -1.0f, 1.0f)};
    v.last_position = position(v);
    v.last_forward = forward(v);
    v.command = drive_command(params_, v.state, v.action[0], v.action[1]);
    v.crashed = false;
  }
  // 2. The dying count down; one whose time is up leaves before this step's physics.
  for (Vehicle& v : pool_) {
    if (v.in_world && !v.active && --v.countdown <= 0) v.in_world = false;
  }
  // Slots shown at the last step whose vehicle is no longer an agent are free now.
  for (int32_t& index : shown_) {
    if (index >= 0 && !(pool_[index].in_world && pool_[index].active)) index = -1;
  }
  // 3. Physics.
  for (int sub = 0; sub < params_.substeps; ++sub) {
    for (Vehicle& v : pool_) {
      if (v.in_world && v.active) substep(params_, v.state, v.command);
    }
    rebuild_rects();
    const int n = overlapping_pairs(grid_, rects_, pairs_.data(), static_cast<int>(pairs_.size()));
    for (int k = 0; k < std::min(n, static_cast<int>(pairs_.size())); ++k) {
      pool_[pairs_[k].first].crashed = pool_[pairs_[k].first].crashed || pool_[pairs_[k].first].active;
      pool_[pairs_[k].second].crashed = pool_[pairs_[k].second].crashed || pool_[pairs_[k].second].active;
    }
  }
  // 4. Localisation, contacts, observation, flags and reward of every active vehicle.
  for (size_t i = 0; i < pool_.size(); ++i) {
    Vehicle& v = pool_[i];
    if (!v.in_world || !v.active) continue;
    VehicleStep& facts = step_facts_[v.slot];
    ++v.steps;
    localize_and_check(v, facts);
    facts.crash_vehicle = v.crashed;
    facts.arrived = navigator_.arrived(v.nav, position(v));
    facts.max_step = v.steps >= config_.horizon;
    tally_.speed_sum_kmh += speed_kmh(v.state);
    ++tally_.speed_steps;
    observe_vehicle(static_cast<int32_t>(i), obs_.data() + static_cast<size_t>(v.slot) * obs_size());
    facts.reward = reward(v, facts);
  }
  // 5. Finishing: arrivals leave at once, the others freeze for delay_done steps.
  for (Vehicle& v : pool_) {
    if (!v.in_world || !v.active) continue;
    const VehicleStep& facts = step_facts_[v.slot];
    if (!(facts.arrived || facts.out_of_road || facts.crash_vehicle || facts.max_step)) continue;
    tally_.arrived += facts.arrived;
    tally_.crashed += facts.crash_vehicle;
    tally_.out_of_road += facts.out_of_road;
    tally_.max_step += !facts.arrived && !facts.crash_vehicle && !facts.out_of_road;
    v.active = false;
    v.standing = facts.arrived         ? Standing::kArrived
                 : facts.crash_vehicle ? Standing::kCrashed
                 : facts.out_of_road   ? Standing::kOutOfRoad
                                       : Standing::kOutOfSteps;
    if (facts.arrived) {
      v.in_world = false;
    } else {
      v.countdown = config_.delay_done;
    }
  }
  // 6. At most one respawn.
  int active = 0, in_world = 0;
  for (const Vehicle& v : pool_) {
    active += v.in_world && v.active;
    in_world += v.in_world;
  }
  if (t_ < config_.horizon && in_world < config_.num_agents) {
    rebuild_rects();
    int32_t free[64];
    int count = 0;
    const RoadNetwork& net = assets_->map.network;
    for (int32_t safe : assets_->safe_slots) {
      const DriveAssets::SpawnSlot& place = assets_->slots[safe];
      const Lane& lane = net.lane(place.lane);
      const OrientedRect region =
          OrientedRect::from_heading(lane.position(kSlotLength / 2, 0), lane.heading_theta_at(kSlotLength / 2),
                                     kSlotLength / 2, kSlotHalfWidth);
      bool taken = false;
      grid_.for_each_within(region.centre, region.bounding_radius() + grid_.max_bounding_radius(),
                            [&](int32_t j) { taken = taken || overlap(region, rects_[j]); });
      if (!taken && count < 64) free[count++] = safe;
    }
    int32_t slot = -1;
    for (int k = 0; k < slots() && slot < 0; ++k) {
      if (shown_[k] < 0) slot = k;
    }
    if (count > 0 && slot >= 0) {
      const int32_t place = free[random_.integer_below(count)];
      // The grid already holds every other vehicle, all its lidar sees (it never sees itself).
      const int32_t index = spawn(place, false, slot);
      VehicleStep ignored;
      localize_and_check(pool_[index], ignored);
      observe_vehicle(index, obs_.data() + static_cast<size_t>(slot) * obs_size());
      shown_[slot] = index;
      ++active;
    }
  }
  // Slots with nothing to show are zero.
  for (int k = 0; k < slots(); ++k) {
    if (shown_[k] < 0) std::fill_n(obs_.data() + static_cast<size_t>(k) * obs_size(), obs_size(), 0.0f);
  }
  // 7. The episode's end.
  const bool head = config_.version == MetaDriveVersion::kMetaDriveHead;
  const bool forced = head ? t_ > 5 * config_.horizon : t_ >= 5 * config_.horizon;
  if (forced) {
    for (int k = 0; k < slots(); ++k) {
      if (shown_[k] < 0 || !pool_[shown_[k]].active) continue;
      step_facts_[k].max_step = true;
      ++tally_.max_step;
    }
  }
  over_ = active == 0 || forced;
}

void DriveWorld::write_state(float* out) const {
  const RoadNetwork& net = assets_->map.network;
  for (int k = 0; k < slots(); ++k) {
    float* o = out + static_cast<size_t>(k) * kStatePerVehicle;
    std::fill_n(o, kStatePerVehicle, 0.0f);
    if (shown_[k] < 0) continue;
    const Vehicle& v = pool_[shown_[k]];
    const Vec2 f = forward(v);
    const double speed = speed_kmh(v.state);
    const double w = navigator_.lane_width(v.nav);
    const double middle = (navigator_.lane_num(v.nav) / 2.0 - 0.5) * w;
    const RoadId next = navigator_.next_road(v.nav);
    const RoadId roads[2] = {navigator_.current_road(v.nav), next == kNoId ? navigator_.current_road(v.nav) : next};
    o[0] = static_cast<float>(v.state.x / kStateScale);
    o[1] = static_cast<float>(v.state.y / kStateScale);
    o[2] = static_cast<float>(speed * f.x / kStateSpeedScale);
    o[3] = static_cast<float>(speed * f.y / kStateSpeedScale);
    o[4] = static_cast<float>(f.x);
    o[5] = static_cast<float>(f.y);
    for (int c = 0; c < 2; ++c) {
      const Lane& ref = net.lane(net.road(roads[c]).first_lane);
      const Vec2 point = ref.position(ref.length(), middle);
      o[6 + 2 * c] = static_cast<float>(point.x / kStateScale);
      o[7 + 2 * c] = static_cast<float>(point.y / kStateScale);
    }
    o[10] = 1.0f;
  }
}

void DriveWorld::write_positions(float* out) const {
  for (int k = 0; k < slots(); ++k) {
    const bool there = shown_[k] >= 0;
    out[2 * k] = there ? static_cast<float>(pool_[shown_[k]].state.x) : 0.0f;
    out[2 * k + 1] = there ? static_cast<float>(pool_[shown_[k]].state.y) : 0.0f;
  }
}

void DriveWorld::vehicles(std::vector<Shown>& out) const {
  out.clear();
  const RoadNetwork& net = assets_->map.network;
  for (size_t i = 0; i < pool_.size(); ++i) {
    const Vehicle& v = pool_[i];
    const bool shown = std::find(shown_.begin(), shown_.end(), static_cast<int32_t>(i)) != shown_.end();
    if (!v.in_world && !shown) continue;
    const Lane& final_lane = net.lane(navigator_.final_lane(v.nav));
    out.push_back({v.state, v.active || shown ? v.slot : -1, v.standing, final_lane.end()});
  }
}

}  // namespace covey::drive

namespace covey::drive {

namespace {

int64_t json_int_in(const nlohmann::json& j, const std::string& key, const std::string& where, int64_t lo, int64_t hi) {
  const int64_t v = json_integer(json_field(j, key, where), where + "." + key);
  if (v < lo || v > hi) {
    throw InputError(where + "." + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + std::to_string(v));
  }
  return v;
}

double json_finite(const nlohmann::json& j, const std::string& key, const std::string& where) {
  const double v = json_number(json_field(j, key, where), where + "." + key);
  if (!std::isfinite(v)) throw InputError(where + "." + key + " must be finite");
  return v;
}

}  // namespace

nlohmann::json DriveWorld::save_state() const {
  nlohmann::json vehicles = nlohmann::json::array();
  for (size_t i = 0; i < pool_.size(); ++i) {
    const Vehicle& v = pool_[i];
    if (!v.in_world) {
      vehicles.push_back(nullptr);
      continue;
    }
    vehicles.push_back({{"x", v.state.x}, {"y", v.state.y}, {"heading", v.state.heading},
                        {"forward_speed", v.state.forward_speed}, {"lateral_speed", v.state.lateral_speed},
                        {"yaw_rate", v.state.yaw_rate}, {"route", v.nav.route}, {"t0", v.nav.t0}, {"t1", v.nav.t1},
                        {"lane", v.nav.lane}, {"on_lane", v.nav.on_lane}, {"serial", v.serial}, {"slot", v.slot},
                        {"steps", v.steps}, {"countdown", v.countdown}, {"active", v.active},
                        {"action", {v.action[0], v.action[1]}},
                        {"previous_action", {v.previous_action[0], v.previous_action[1]}},
                        {"last_position", {v.last_position.x, v.last_position.y}},
                        {"last_forward", {v.last_forward.x, v.last_forward.y}},
                        {"standing", static_cast<int>(v.standing)}});
  }
  nlohmann::json facts = nlohmann::json::array();
  for (const VehicleStep& f : step_facts_) {
    facts.push_back({{"arrived", f.arrived}, {"out_of_road", f.out_of_road}, {"crash_vehicle", f.crash_vehicle},
                     {"max_step", f.max_step}, {"reward", f.reward}});
  }
  const auto r = random_.state();
  return {{"t", t_},
          {"next_serial", next_serial_},
          {"over", over_},
          {"random", {r[0], r[1], r[2], r[3]}},
          {"tally", {{"vehicles", tally_.vehicles}, {"arrived", tally_.arrived}, {"crashed", tally_.crashed},
                     {"out_of_road", tally_.out_of_road}, {"max_step", tally_.max_step},
                     {"speed_sum_kmh", tally_.speed_sum_kmh}, {"speed_steps", tally_.speed_steps}}},
          {"shown", shown_},
          {"vehicles", std::move(vehicles)},
          {"facts", std::move(facts)},
          {"obs", obs_}};
}

void DriveWorld::load_state(const nlohmann::json& s) {
  const std::string w = "state";
  if (!s.is_object()) throw InputError("state must be a JSON object");
  const int64_t big = int64_t{1} << 53;
  const int64_t t = json_int_in(s, "t", w, 0, big);
  const int64_t next_serial = json_int_in(s, "next_serial", w, 0, big);
  const bool over = json_bool(json_field(s, "over", w), w + ".over");
  const auto r = json_random_state(json_field(s, "random", w), w + ".random");
  const auto& tj = json_field(s, "tally", w);
  Tally tally;
  tally.vehicles = json_int_in(tj, "vehicles", w + ".tally", 0, big);
  tally.arrived = json_int_in(tj, "arrived", w + ".tally", 0, big);
  tally.crashed = json_int_in(tj, "crashed", w + ".tally", 0, big);
  tally.out_of_road = json_int_in(tj, "out_of_road", w + ".tally", 0, big);
  tally.max_step = json_int_in(tj, "max_step", w + ".tally", 0, big);
  tally.speed_sum_kmh = json_finite(tj, "speed_sum_kmh", w + ".tally");
  tally.speed_steps = json_int_in(tj, "speed_steps", w + ".tally", 0, big);

  const RoadNetwork& net = assets_->map.network;
  std::vector<Vehicle> pool(pool_.size());
  const auto& vj = json_array(json_field(s, "vehicles", w), w + ".vehicles");
  if (vj.size() != pool.size()) {
    throw InputError("state.vehicles must hold " + std::to_string(pool.size()) + " entries (null for an empty one)");
  }
  for (size_t k = 0; k < vj.size(); ++k) {
    const std::string at = w + ".vehicles[" + std::to_string(k) + "]";
    if (vj[k].is_null()) continue;
    if (!vj[k].is_object()) throw InputError(at + " must be an object or null");
    Vehicle& v = pool[k];
    v.in_world = true;
    v.state.x = json_finite(vj[k], "x", at);
    v.state.y = json_finite(vj[k], "y", at);
    v.state.heading = json_finite(vj[k], "heading", at);
    v.state.forward_speed = json_finite(vj[k], "forward_speed", at);
    if (v.state.forward_speed < 0) throw InputError(at + ".forward_speed must not be negative");
    v.state.lateral_speed = json_finite(vj[k], "lateral_speed", at);
    v.state.yaw_rate = json_finite(vj[k], "yaw_rate", at);
    v.nav.route = static_cast<int32_t>(json_int_in(vj[k], "route", at, 0, assets_->routes.size() - 1));
    const auto hops = static_cast<int64_t>(assets_->routes.route(v.nav.route).roads.size());
    v.nav.t0 = static_cast<int32_t>(json_int_in(vj[k], "t0", at, 0, hops - 1));
    v.nav.t1 = static_cast<int32_t>(json_int_in(vj[k], "t1", at, v.nav.t0, hops - 1));
    v.nav.lane = static_cast<LaneId>(json_int_in(vj[k], "lane", at, 0, net.lane_count() - 1));
    v.nav.on_lane = json_bool(json_field(vj[k], "on_lane", at), at + ".on_lane");
    v.serial = json_int_in(vj[k], "serial", at, 0, next_serial - 1);
    v.active = json_bool(json_field(vj[k], "active", at), at + ".active");
    v.slot = static_cast<int32_t>(json_int_in(vj[k], "slot", at, v.active ? 0 : -1, slots() - 1));
    v.steps = static_cast<int32_t>(json_int_in(vj[k], "steps", at, 0, 5 * int64_t{config_.horizon} + 1));
    v.countdown = static_cast<int32_t>(json_int_in(vj[k], "countdown", at, 0, config_.delay_done));
    auto pair = [&](const char* key) {
      const auto x = json_numbers(json_field(vj[k], key, at), at + "." + key, 2);
      for (double e : x) {
        if (!std::isfinite(e)) throw InputError(at + "." + key + " must be finite");
      }
      return x;
    };
    const auto a = pair("action"), pa = pair("previous_action"), lp = pair("last_position"), lf = pair("last_forward");
    for (int c = 0; c < 2; ++c) {
      if (std::abs(a[c]) > 1 || std::abs(pa[c]) > 1) throw InputError(at + ": actions must be in [-1, 1]");
      v.action[c] = static_cast<float>(a[c]);
      v.previous_action[c] = static_cast<float>(pa[c]);
    }
    v.standing = static_cast<Standing>(json_int_in(vj[k], "standing", at, 0, 4));
    if (v.active != (v.standing == Standing::kDriving)) {
      throw InputError(at + ".standing must be 0 (driving) exactly for an active vehicle");
    }
    v.last_position = {lp[0], lp[1]};
    v.last_forward = {lf[0], lf[1]};
    v.command = drive_command(params_, v.state, v.action[0], v.action[1]);
  }
  const auto shown = json_numbers(json_field(s, "shown", w), w + ".shown", slots());
  std::vector<int32_t> shown_ids(slots());
  for (int k = 0; k < slots(); ++k) {
    const double x = shown[k];
    if (x != std::floor(x) || x < -1 || x >= static_cast<double>(pool.size())) {
      throw InputError("state.shown[" + std::to_string(k) + "] must be -1 or a vehicle's pool index");
    }
    shown_ids[k] = static_cast<int32_t>(x);
  }
  const auto obs = json_numbers(json_field(s, "obs", w), w + ".obs", static_cast<long>(obs_.size()));
  const auto& fj = json_array(json_field(s, "facts", w), w + ".facts");
  if (static_cast<int>(fj.size()) != slots()) throw InputError("state.facts must hold one entry per slot");
  std::vector<VehicleStep> facts(slots());
  for (int k = 0; k < slots(); ++k) {
    const std::string at = w + ".facts[" + std::to_string(k) + "]";
    facts[k].arrived = json_bool(json_field(fj[k], "arrived", at), at + ".arrived");
    facts[k].out_of_road = json_bool(json_field(fj[k], "out_of_road", at), at + ".out_of_road");
    facts[k].crash_vehicle = json_bool(json_field(fj[k], "crash_vehicle", at), at + ".crash_vehicle");
    facts[k].max_step = json_bool(json_field(fj[k], "max_step", at), at + ".max_step");
    facts[k].reward = json_finite(fj[k], "reward", at);
  }
  // Who is shown where: an active vehicle in its own slot; a slot shows a vehicle in the world,
  // or one that arrived at the last step (it has left).
  for (int k = 0; k < slots(); ++k) {
    const int32_t i = shown_ids[k];
    if (i < 0) continue;
    const std::string at = "state.shown[" + std::to_string(k) + "]";
    if (!pool[i].in_world && !facts[k].arrived) throw InputError(at + " names no vehicle and none arrived there");
    if (pool[i].in_world && pool[i].active && pool[i].slot != k) throw InputError(at + " names a vehicle of another slot");
  }
  for (size_t i = 0; i < pool.size(); ++i) {
    const Vehicle& v = pool[i];
    if (!v.in_world) continue;
    const std::string at = "state.vehicles[" + std::to_string(i) + "]";
    if (v.active && shown_ids[v.slot] != static_cast<int32_t>(i)) throw InputError(at + ".slot: its slot does not show it");
    if (!v.active && v.countdown < 1) throw InputError(at + ".countdown must be at least 1 for a frozen vehicle");
  }
  // Everything is valid: commit.
  t_ = t;
  next_serial_ = next_serial;
  over_ = over;
  random_.set_state(r);
  tally_ = tally;
  pool_ = std::move(pool);
  shown_ = std::move(shown_ids);
  for (size_t i = 0; i < obs_.size(); ++i) obs_[i] = static_cast<float>(obs[i]);
  step_facts_ = std::move(facts);
  rebuild_rects();
}

}  // namespace covey::drive
