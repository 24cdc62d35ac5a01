// DriveWorld: one episode of a MetaDrive multi-agent scenario (intersection, roundabout,
// bottleneck): vehicles that spawn, drive, crash, leave the road, arrive and respawn, stepped in
// MetaDrive's order. docs/envs/drive.md states every rule; the comments here say why the code does
// what it does.
//
// One step (MultiAgentMetaDrive.step, metadrive 0.4 / HEAD, with the 0.2.5 differences the
// version selects):
//  1. each active vehicle takes its action (clipped to [-1, 1]): its last position and heading are
//     kept for the reward and the yaw feature, and the action becomes its drive command;
//  2. dying vehicles (crashed, off the road or out of steps) count down; one whose 25 steps are
//     over leaves the world;
//  3. 5 physics sub-steps of 0.02 s: every active vehicle moves (dying ones are frozen obstacles),
//     then every overlapping pair of footprints flags its active vehicles as crashed;
//  4. each active vehicle is localised (navigation.h) and checked against the lane lines and the
//     sidewalks; then its observation, its done flags and its reward are computed, all on the
//     world as it is now (other vehicles that finish this step are still in it);
//  5. vehicles that arrived leave the world at once, the others that finished start dying;
//  6. while the step count is below the horizon and active + dying vehicles are fewer than
//     num_agents, at most one vehicle respawns, at a free respawn place drawn uniformly (its
//     observation is computed at once: it sees the dying vehicles, and the others see it from the
//     next step on);
//  7. the episode ends when no active vehicle is left (or at the forced stop, 5 horizons).
//
// Agents and slots: the env has num_agents + 1 agent slots. A vehicle keeps its slot while it is
// active; at the step it finishes it is shown there once more (its final observation, reward and
// flag); the slot is free from the next step on, and a respawned vehicle takes the lowest free
// slot (the extra slot holds the one vehicle that may respawn in a step where num_agents are
// shown).
//
// Randomness: every draw (initial slots, jitter, destinations, respawn places) comes from one
// generator seeded by reset(seed) and saved with the state. MetaDrive draws its respawn places
// from fresh OS entropy and its spawns from a generator seeded once per process, so no seed of it
// can be matched; here a seed fixes an episode.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "covey/core/random.h"
#include "covey/envs/drive/contacts.h"
#include "covey/envs/drive/distance_detector.h"
#include "covey/envs/drive/lidar.h"
#include "covey/envs/drive/maps.h"
#include "covey/envs/drive/navigation.h"
#include "covey/envs/drive/spatial_grid.h"
#include "covey/envs/drive/vehicle.h"

namespace covey::drive {

enum class Scenario : uint8_t { kIntersection, kRoundabout, kBottleneck };

struct WorldConfig {
  Scenario scenario = Scenario::kIntersection;
  MetaDriveVersion version = MetaDriveVersion::kMetaDriveHead;
  VehicleModel model = VehicleModel::kKinematic;
  int num_agents = 30;
  int horizon = 1000;     // respawning stops at it; a vehicle's own step limit
  int delay_done = 25;    // steps a finished vehicle stays as a frozen obstacle
  double exit_length = 60;
  double success_reward = 10;
  double out_of_road_penalty = 10;
  double crash_vehicle_penalty = 10;
  double driving_reward = 1;
  double speed_reward = 0.1;
  // Not the reference's: the nearest other active vehicles within neighbour_radius appended to
  // the observation (kNeighbourFeatures each), for set encoders and graph critics.
  int max_neighbours = 0;
  double neighbour_radius = 10;  // CoPO's mean-field neighbourhood (mf_nei_distance)
};

// What does not change between episodes: the map, its routes, spawn places and line boxes.
// Immutable once made, so one serves every env made with the same parameters.
struct DriveAssets {
  struct SpawnSlot {
    int32_t spawn = 0;  // index into map.spawns
    LaneId lane = kNoId;
    double s = 0;       // 4 + 8 j on the spawn road's lane
  };
  DriveAssets(const WorldConfig& config);
  DriveMap map;
  Routes routes;
  std::vector<SpawnSlot> slots;      // MetaDrive's order: spawn road, lane, slot
  std::vector<int32_t> safe_slots;   // the slots with j == 0: where vehicles respawn
  std::unique_ptr<StaticBoxGrid> lines;  // line boxes and sidewalk pieces, tagged
  Aabb bounds;                       // of every lane's surface, grown by a margin
  std::vector<Vec2> destinations;    // the distinct ends of the routes' final lanes
};

// Per-vehicle facts of the current step, what the env reports and counts.
struct VehicleStep {
  bool arrived = false, out_of_road = false, crash_vehicle = false, max_step = false;
  double reward = 0;
};

class DriveWorld {
 public:
  static constexpr int kEgoSize = 9;
  static constexpr int kBottleneckEgoSize = 14;
  static constexpr int kLidarBeams = 72;
  static constexpr int kStatePerVehicle = 11;  // COIN's 10 values and the active flag
  // Per neighbour: present, its offset ahead and to the left / radius, its velocity relative to
  // the ego's ahead and to the left / 80 km/h, and the cosine and sine of its heading relative to
  // the ego's.
  static constexpr int kNeighbourFeatures = 7;

  DriveWorld(std::shared_ptr<const DriveAssets> assets, const WorldConfig& config);

  int slots() const { return config_.num_agents + 1; }
  int obs_size() const;
  const WorldConfig& config() const { return config_; }

  void reset(uint64_t seed);
  // actions [slots, 2], finite; entries of free slots and of vehicles shown finished are ignored.
  void step(std::span<const float> actions);

  // The slot's vehicle shown in the last output, or -1 for an empty slot.
  int32_t shown(int slot) const { return shown_[slot]; }
  std::span<const float> obs(int slot) const {
    return {obs_.data() + static_cast<size_t>(slot) * obs_size(), static_cast<size_t>(obs_size())};
  }
  const VehicleStep& facts(int slot) const { return step_facts_[slot]; }
  bool episode_over() const { return over_; }
  int64_t t() const { return t_; }

  // Episode counts so far (every vehicle spawned this episode is one).
  struct Tally {
    int64_t vehicles = 0, arrived = 0, crashed = 0, out_of_road = 0, max_step = 0;
    double speed_sum_kmh = 0;
    int64_t speed_steps = 0;
  };
  const Tally& tally() const { return tally_; }

  // COIN's per-vehicle global state for every slot ([slots, 11]) and positions ([slots, 2]).
  void write_state(float* out) const;
  void write_positions(float* out) const;

  // The whole episode as JSON (every vehicle, the generator, the counts, the last outputs), and
  // back: load_state validates everything first (InputError naming the field) and changes nothing
  // on an error.
  nlohmann::json save_state() const;
  void load_state(const nlohmann::json& state);

  // For drawing: every vehicle in the world or shown this step (an arrived one has left the
  // world but is shown once more), with how it stands.
  enum class Standing : uint8_t { kDriving, kArrived, kCrashed, kOutOfRoad, kOutOfSteps };
  struct Shown {
    VehicleState state;
    int32_t slot;  // its agent slot, -1 once frozen
    Standing standing;
    Vec2 destination;
  };
  void vehicles(std::vector<Shown>& out) const;
  const DriveAssets& assets() const { return *assets_; }
  double vehicle_length() const { return params_.length; }
  double vehicle_width() const { return params_.width; }

 private:
  struct Vehicle {
    VehicleState state;
    Navigation nav;
    int64_t serial = 0;
    int32_t slot = -1;      // its agent slot while active
    int32_t steps = 0;      // its own episode length
    int32_t countdown = 0;  // while dying: steps until it leaves
    bool in_world = false;
    bool active = false;    // an agent; else a frozen obstacle
    std::array<float, 2> action{}, previous_action{};
    Vec2 last_position, last_forward;
    DriveCommand command;
    bool crashed = false;   // this step
    Standing standing = Standing::kDriving;
  };

  int32_t spawn(int32_t slot_index, bool jitter, int32_t agent_slot);
  void localize_and_check(Vehicle& v, VehicleStep& facts);
  double reward(const Vehicle& v, const VehicleStep& facts) const;
  void observe_vehicle(int32_t index, float* out) const;
  void observe_neighbours(int32_t index, float* out) const;
  void rebuild_rects();
  int32_t free_pool_entry() const;
  Vec2 position(const Vehicle& v) const { return {v.state.x, v.state.y}; }
  Vec2 forward(const Vehicle& v) const { return unit_vector(v.state.heading); }
  OrientedRect footprint_rect(const VehicleState& s) const {
    return OrientedRect::from_heading({s.x, s.y}, s.heading, params_.length / 2, params_.width / 2);
  }

  std::shared_ptr<const DriveAssets> assets_;
  WorldConfig config_;
  VehicleParams params_;
  Navigator navigator_;
  Lidar lidar_;
  DistanceDetector side_detector_, lane_line_detector_;
  VehicleGrid grid_;
  std::vector<Vehicle> pool_;
  std::vector<OrientedRect> rects_;
  std::vector<uint8_t> present_;
  std::vector<RectPair> pairs_;
  mutable std::vector<int32_t> candidates_;  // lidar candidates: scratch
  std::vector<int32_t> slot_order_;            // reset's shuffle: scratch
  std::vector<int32_t> shown_;  // per slot: the pool index shown, or -1
  std::vector<float> obs_;
  std::vector<VehicleStep> step_facts_;
  FastRandom random_;
  int64_t t_ = 0;
  int64_t next_serial_ = 0;
  bool over_ = false;
  Tally tally_;
};

}  // namespace covey::drive
