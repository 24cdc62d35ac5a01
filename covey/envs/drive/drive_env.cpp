// drive/intersection, drive/roundabout, drive/bottleneck — MetaDrive's multi-agent scenarios
// (covey/envs/drive/world.h steps them; docs/envs/drive.md states every rule). This file is the
// env contract around a DriveWorld: the spec, the outputs of each slot, the episode metrics, the
// parameters and the state.
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/env/entities.h"
#include "covey/env/registry.h"
#include "covey/envs/drive/world.h"

namespace covey::drive {

namespace {

enum Metric : int {
  kVehicles,
  kSuccessRate,
  kCrashRate,
  kOutOfRoadRate,
  kMaxStepRate,
  kEfficiency,
  kSafety,
  kMeanSpeed,
  kMetricCount
};

const char* scenario_name(Scenario s) {
  switch (s) {
    case Scenario::kIntersection: return "intersection";
    case Scenario::kRoundabout: return "roundabout";
    case Scenario::kBottleneck: return "bottleneck";
  }
  return "?";
}

// Envs made with the same parameters share their map and its tables (immutable).
std::shared_ptr<const DriveAssets> shared_assets(const WorldConfig& c) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const DriveAssets>> cache;
  const std::string key = std::string(scenario_name(c.scenario)) + "|" +
                          std::to_string(static_cast<int>(c.version)) + "|" + std::to_string(c.exit_length);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto found = cache[key].lock()) return found;
  auto made = std::make_shared<const DriveAssets>(c);
  cache[key] = made;
  return made;
}

class DriveEnv final : public Env {
 public:
  DriveEnv(Scenario scenario, const ParamValues& p)
      : world_(assets_for(scenario, p), config(scenario, p)), entities_(neighbour_entities(world_)) {
    spec_.name = std::string("drive/") + scenario_name(scenario);
    AgentGroup g;
    g.name = "vehicle";
    for (int k = 0; k < world_.slots(); ++k) g.agents.push_back("vehicle_" + std::to_string(k));
    g.obs_shape = {world_.obs_size()};
    // MetaDrive's observation is normalised to about [0, 1] element by element: 1 each.
    g.obs_scale.assign(static_cast<size_t>(world_.obs_size()), 1.0f);
    g.action_space = Space::box(-1.0, 1.0, {2});
    if (world_.config().max_neighbours > 0) g.entities = entities_.spec_with_scales(g.obs_scale);
    spec_.groups.push_back(std::move(g));
    spec_.safety = {{"crash_rate", "out_of_road_rate"}, "no vehicle crashed or left the road during the episode"};
    spec_.state_shape = {static_cast<int64_t>(world_.slots()) * DriveWorld::kStatePerVehicle};
    spec_.episode_limit = 5 * static_cast<int64_t>(world_.config().horizon) + 1;
    spec_.position_dim = 2;
    spec_.metrics = {
        {"vehicles", "distinct vehicles of the episode (respawned ones are new)"},
        {"success_rate", "the fraction of the episode's vehicles that arrived"},
        {"crash_rate", "the fraction that crashed into another vehicle"},
        {"out_of_road_rate", "the fraction that left the road (or touched a continuous line)"},
        {"max_step_rate", "the fraction that ran out of steps (none of the three above)"},
        {"efficiency", "(arrived - crashed - out of road) / 1000, CoPO's"},
        {"safety", "crashed + out of road, a count (lower is better; COIN reports its negative)"},
        {"mean_speed_kmh", "mean speed over the active vehicle-steps, km/h"},
    };
  }
  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    world_.reset(seed);
    write(out, false);
  }
  void step(const ActionSlot& actions, const OutputSlot& out) override {
    world_.step({actions[0].box, static_cast<size_t>(world_.slots()) * 2});
    write(out, true);
    *out.episode_end = world_.episode_over() ? 1 : 0;
  }
  void observe(const OutputSlot& out) const override { write(out, false); }
  nlohmann::json save_state() const override { return world_.save_state(); }
  void load_state(const nlohmann::json& state) override { world_.load_state(state); }
  // What covey render draws (covey/envs/drive/draw.js): every vehicle's pose, slot, standing and
  // destination, the map's destinations, and with the first frame of an episode the map itself
  // (each lane's centre line every 2 m with its width, every line box's segment and kind).
  nlohmann::json frame() const override {
    std::vector<DriveWorld::Shown> shown;
    world_.vehicles(shown);
    const DriveAssets& assets = world_.assets();
    const RoadNetwork& net = assets.map.network;
    const std::vector<Vec2>& ends = assets.destinations;
    nlohmann::json vehicles = nlohmann::json::array();
    for (const DriveWorld::Shown& v : shown) {
      int32_t d = 0;
      while (d + 1 < static_cast<int32_t>(ends.size()) && norm(ends[d] - v.destination) > 1e-6) ++d;
      vehicles.push_back({v.state.x, v.state.y, v.state.heading, v.slot, static_cast<int>(v.standing), d});
    }
    nlohmann::json destinations = nlohmann::json::array();
    for (Vec2 e : ends) destinations.push_back({e.x, e.y});
    nlohmann::json f = {{"t", world_.t()},
                        {"length", world_.vehicle_length()},
                        {"width", world_.vehicle_width()},
                        {"vehicles", std::move(vehicles)},
                        {"destinations", std::move(destinations)}};
    if (world_.t() == 0) {
      nlohmann::json lanes = nlohmann::json::array(), lines = nlohmann::json::array();
      std::vector<Vec2> points;
      for (const Lane& lane : net.lanes()) {
        lane.polyline(2.0, 0.0, points);
        nlohmann::json l = {lane.width()};
        for (Vec2 p : points) {
          l.push_back(p.x);
          l.push_back(p.y);
        }
        lanes.push_back(std::move(l));
      }
      for (const LineSegment& line : net.line_segments()) {
        const int kind = line.yellow ? 0 : line.type == LineType::kBroken ? 2 : 1;
        lines.push_back({line.a.x, line.a.y, line.b.x, line.b.y, kind});
      }
      f["map"] = {{"lanes", std::move(lanes)}, {"lines", std::move(lines)}};
    }
    return f;
  }

  nlohmann::json step_facts() const override {
    nlohmann::json facts = nlohmann::json::array();
    for (int k = 0; k < world_.slots(); ++k) {
      const VehicleStep& f = world_.facts(k);
      facts.push_back({{"arrive_dest", f.arrived}, {"out_of_road", f.out_of_road},
                       {"crash_vehicle", f.crash_vehicle}, {"max_step", f.max_step}});
    }
    return {{"vehicles", std::move(facts)}};
  }

 private:
  static WorldConfig config(Scenario scenario, const ParamValues& p) {
    WorldConfig c;
    c.scenario = scenario;
    c.version = p.get_choice("metadrive_version") == "0.2.5" ? MetaDriveVersion::kMetaDrive025
                                                             : MetaDriveVersion::kMetaDriveHead;
    c.model = p.get_choice("dynamics") == "dynamic" ? VehicleModel::kDynamic : VehicleModel::kKinematic;
    c.num_agents = static_cast<int>(p.get_int("num_agents"));
    c.horizon = static_cast<int>(p.get_int("horizon"));
    c.delay_done = static_cast<int>(p.get_int("delay_done"));
    c.exit_length = p.get_double("exit_length");
    c.success_reward = p.get_double("success_reward");
    c.out_of_road_penalty = p.get_double("out_of_road_penalty");
    c.crash_vehicle_penalty = p.get_double("crash_vehicle_penalty");
    c.driving_reward = p.get_double("driving_reward");
    c.speed_reward = p.get_double("speed_reward");
    c.max_neighbours = p.get_bool("observe_neighbours") ? static_cast<int>(p.get_int("max_neighbours")) : 0;
    c.neighbour_radius = p.get_double("neighbour_radius");
    return c;
  }
  // With observe_neighbours: entity k is the k-th nearest other active vehicle within the radius,
  // copied from the observation's neighbour block (its present flag decides the mask).
  static EntityLayout neighbour_entities(const DriveWorld& world) {
    const int n = std::max(world.config().max_neighbours, 1);
    EntityLayout layout(n, {"ahead", "left", "dv_ahead", "dv_left", "cos_heading", "sin_heading"}, {"vehicle"},
                        "entity k: the k-th nearest other active vehicle within neighbour_radius, in the ego's frame "
                        "(the observation's neighbour block), masked where there is none");
    const int base = world.obs_size() - world.config().max_neighbours * DriveWorld::kNeighbourFeatures;
    for (int k = 0; k < world.config().max_neighbours; ++k) {
      const int32_t b = base + k * DriveWorld::kNeighbourFeatures;
      layout.add(0, {b + 1, b + 2, b + 3, b + 4, b + 5, b + 6});
    }
    return layout;
  }
  static std::shared_ptr<const DriveAssets> assets_for(Scenario scenario, const ParamValues& p) {
    return shared_assets(config(scenario, p));
  }

  void write(const OutputSlot& out, bool stepped) const {
    const GroupOutputs& g = out.groups[0];
    const int n = world_.obs_size();
    for (int k = 0; k < world_.slots(); ++k) {
      const bool shown = world_.shown(k) >= 0;
      g.active[k] = shown ? 1 : 0;
      const auto o = world_.obs(k);
      std::copy(o.begin(), o.end(), g.obs + static_cast<size_t>(k) * n);
      if (!stepped) continue;
      const VehicleStep& f = world_.facts(k);
      const bool terminated = shown && (f.arrived || f.out_of_road || f.crash_vehicle);
      g.reward[k] = shown ? f.reward : 0.0;
      g.terminated[k] = terminated ? 1 : 0;
      g.truncated[k] = shown && !terminated && f.max_step ? 1 : 0;
    }
    if (g.entities) {
      const int m = world_.config().max_neighbours, F = DriveWorld::kNeighbourFeatures - 1;
      entities_.write_group(g, world_.slots(), n);
      for (int k = 0; k < world_.slots(); ++k) {
        if (!g.active[k]) continue;
        const float* block = g.obs + static_cast<size_t>(k) * n + (n - m * DriveWorld::kNeighbourFeatures);
        for (int e = 0; e < m; ++e) {
          if (block[e * DriveWorld::kNeighbourFeatures] == 0.0f) {
            entities_.hide(g.entities + static_cast<size_t>(k) * m * F, g.entity_mask + static_cast<size_t>(k) * m,
                           g.entity_kind + static_cast<size_t>(k) * m, e);
          }
        }
      }
    }
    world_.write_state(out.state);
    if (out.positions) world_.write_positions(out.positions);
    const DriveWorld::Tally& t = world_.tally();
    const double vehicles = static_cast<double>(std::max<int64_t>(t.vehicles, 1));
    out.metrics[kVehicles] = static_cast<double>(t.vehicles);
    out.metrics[kSuccessRate] = static_cast<double>(t.arrived) / vehicles;
    out.metrics[kCrashRate] = static_cast<double>(t.crashed) / vehicles;
    out.metrics[kOutOfRoadRate] = static_cast<double>(t.out_of_road) / vehicles;
    out.metrics[kMaxStepRate] = static_cast<double>(t.max_step) / vehicles;
    out.metrics[kEfficiency] = static_cast<double>(t.arrived - t.crashed - t.out_of_road) / 1000.0;
    out.metrics[kSafety] = static_cast<double>(t.crashed + t.out_of_road);
    out.metrics[kMeanSpeed] = t.speed_steps > 0 ? t.speed_sum_kmh / static_cast<double>(t.speed_steps) : 0.0;
  }

  EnvSpec spec_;
  DriveWorld world_;
  EntityLayout entities_;
};

std::vector<ParamDef> drive_params(int num_agents) {
  return {
      ParamDef::integer("num_agents", num_agents, 1, 48,
                        "vehicles at the start, kept up by respawning (the reference's default)"),
      ParamDef::choice("metadrive_version", "0.4", {"0.4", "0.2.5"},
                       "the reference version where they differ (0.4: COIN's; 0.2.5: CoPO's)"),
      ParamDef::choice("dynamics", "kinematic", {"kinematic", "dynamic"},
                       "the vehicle model: a kinematic bicycle, or a dynamic one with tyre forces"),
      ParamDef::integer("horizon", 1000, 1, 1000000, "respawning stops at this step; a vehicle's own step limit"),
      ParamDef::integer("delay_done", 25, 1, 1000, "steps a crashed or stopped vehicle stays as an obstacle"),
      ParamDef::real("exit_length", 60, 18, 1000, "each arm's length in metres (spawn slots: (exit_length - 10) / 8)"),
      ParamDef::real("success_reward", 10, -1e6, 1e6, "the reward on arrival"),
      ParamDef::real("out_of_road_penalty", 10, -1e6, 1e6, "subtracted on leaving the road"),
      ParamDef::real("crash_vehicle_penalty", 10, -1e6, 1e6, "subtracted on a crash"),
      ParamDef::real("driving_reward", 1, -1e6, 1e6, "per metre of progress along the route"),
      ParamDef::real("speed_reward", 0.1, -1e6, 1e6, "times speed / 80 km/h, per step"),
      ParamDef::boolean("observe_neighbours", false,
                        "append the nearest other vehicles to the observation and expose them as an entity set "
                        "(not the reference's)"),
      ParamDef::integer("max_neighbours", 8, 1, 64, "with observe_neighbours: how many"),
      ParamDef::real("neighbour_radius", 10, 0.1, 1000, "with observe_neighbours: within how many metres"),
  };
}

const EnvRegistrar registered({
    {"drive/intersection", "MetaDrive's multi-agent intersection: 30 vehicles through a 4-arm junction",
     drive_params(30), [](const ParamValues& p) { return std::make_unique<DriveEnv>(Scenario::kIntersection, p); }},
    {"drive/roundabout", "MetaDrive's multi-agent roundabout: 40 vehicles through a 4-arm roundabout",
     drive_params(40), [](const ParamValues& p) { return std::make_unique<DriveEnv>(Scenario::kRoundabout, p); }},
    {"drive/bottleneck", "MetaDrive's multi-agent bottleneck: 20 vehicles through a one-lane neck both ways",
     drive_params(20), [](const ParamValues& p) { return std::make_unique<DriveEnv>(Scenario::kBottleneck, p); }},
});

}  // namespace

}  // namespace covey::drive
