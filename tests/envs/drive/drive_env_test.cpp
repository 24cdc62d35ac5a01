// The drive envs on hand-built scenes (covey/envs/drive/world.h, docs/envs/drive.md): the initial
// spawn, arrival, crashes and frozen obstacles, leaving the road, a vehicle's own step limit,
// respawning into a freed slot, the observation's layout and the episode's metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"
#include "covey/envs/drive/maps.h"
#include "covey/envs/drive/navigation.h"

namespace covey {
namespace {

using DriveParams = std::map<std::string, std::string>;

struct DriveScene {
  explicit DriveScene(const std::string& env, DriveParams p = {}) : factory(env, p) {
    made = factory.make();
    out = std::make_unique<EnvOutputs>(made->spec());
    actions = std::make_unique<EnvActions>(made->spec());
    made->reset(7, out->slot);
  }
  int slots() const { return static_cast<int>(made->spec().groups[0].num_agents()); }
  int obs_size() const { return static_cast<int>(made->spec().groups[0].obs_size()); }
  void act(float steer, float throttle) {
    for (int k = 0; k < slots(); ++k) {
      actions->box[0][2 * k] = steer;
      actions->box[0][2 * k + 1] = throttle;
    }
  }
  void step() { made->step(actions->slot, out->slot); }
  const EnvOutputs::Group& g() const { return out->groups[0]; }
  double metric(const std::string& name) const {
    const auto& m = made->spec().metrics;
    for (size_t i = 0; i < m.size(); ++i) {
      if (m[i].name == name) return out->metrics[i];
    }
    ADD_FAILURE() << "no metric " << name;
    return 0;
  }
  EnvFactory factory;
  std::unique_ptr<Env> made;
  std::unique_ptr<EnvOutputs> out;
  std::unique_ptr<EnvActions> actions;
};

TEST(DriveEnv, SpawnsNumAgentsVehiclesInDistinctSlotsAndKeepsOneSlotFree) {
  for (const auto& [env, n, obs] : std::vector<std::tuple<std::string, int, int>>{
           {"drive/intersection", 30, 91}, {"drive/roundabout", 40, 91}, {"drive/bottleneck", 20, 96}}) {
    SCOPED_TRACE(env);
    DriveScene s(env);
    EXPECT_EQ(s.slots(), n + 1);
    EXPECT_EQ(s.obs_size(), obs);
    for (int k = 0; k < n; ++k) EXPECT_EQ(s.g().active[k], 1) << "slot " << k;
    EXPECT_EQ(s.g().active[n], 0);
    EXPECT_EQ(s.metric("vehicles"), n);
    const nlohmann::json state = s.made->save_state();
    std::set<std::pair<double, double>> places;
    for (const auto& v : state["vehicles"]) {
      if (!v.is_null()) places.insert({std::round(v["x"].get<double>()), std::round(v["y"].get<double>())});
    }
    EXPECT_EQ(places.size(), static_cast<size_t>(n)) << "two vehicles share a spawn slot";
    for (float x : s.g().obs) {
      EXPECT_GE(x, 0.0f);
      EXPECT_LE(x, 1.0f);
    }
  }
}

// A one-vehicle intersection, its vehicle moved by editing the saved state.
struct OneVehicle : DriveScene {
  OneVehicle() : DriveScene("drive/intersection", {{"num_agents", "1"}}) {}
  nlohmann::json state() const { return made->save_state(); }
  nlohmann::json& vehicle(nlohmann::json& s) const {
    for (auto& v : s["vehicles"]) {
      if (!v.is_null()) return v;
    }
    throw std::logic_error("no vehicle");
  }
};

TEST(DriveEnv, AVehicleThatDrivesStraightAheadStaysOnTheRoadAndIsRewardedForProgress) {
  OneVehicle s;
  s.act(0.0f, 0.5f);
  double total = 0;
  for (int t = 0; t < 20; ++t) {
    s.step();
    ASSERT_EQ(s.g().terminated[0], 0) << "step " << t;
    total += s.g().reward[0];
  }
  // 2 s at up to 2.9 m/s^2 * 0.5: a few metres of progress and some speed.
  EXPECT_GT(total, 1.0);
  EXPECT_LT(total, 10.0);
  EXPECT_GT(s.metric("mean_speed_kmh"), 1.0);
}

// Moves vehicle v of a saved intersection state to 3 m before the end of its route's final lane.
void drive_place_before_arrival(nlohmann::json& v) {
  static const drive::DriveMap map = drive::build_intersection();
  static const drive::Routes routes(map);
  const drive::Route& route = routes.route(v["route"].get<int32_t>());
  const drive::Road& last = map.network.road(route.roads.back());
  const drive::LaneId id = last.first_lane + last.lane_count - 1;
  const drive::Lane& lane = map.network.lane(id);
  const drive::Vec2 p = lane.position(lane.length() - 3, 0);
  v["x"] = p.x;
  v["y"] = p.y;
  v["heading"] = lane.heading_theta_at(lane.length() - 3);
  v["lane"] = id;
  v["t0"] = static_cast<int>(route.roads.size()) - 1;
  v["t1"] = static_cast<int>(route.roads.size()) - 1;
  v["last_position"] = {p.x, p.y};
}

TEST(DriveEnv, ArrivalPaysTenEndsTheFlightAndLeavesRoomForARespawn) {
  OneVehicle s;
  nlohmann::json st = s.state();
  drive_place_before_arrival(s.vehicle(st));
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  EXPECT_EQ(s.g().active[0], 1) << "shown once more";
  EXPECT_EQ(s.g().terminated[0], 1);
  EXPECT_DOUBLE_EQ(s.g().reward[0], 10.0);
  EXPECT_DOUBLE_EQ(s.metric("efficiency"), 0.001);
  // Arrived vehicles leave at once, so one respawns in the same step, into the spare slot: two
  // vehicles this episode, one of them arrived.
  EXPECT_EQ(s.g().active[1], 1);
  EXPECT_EQ(s.metric("vehicles"), 2);
  EXPECT_EQ(s.metric("success_rate"), 0.5);
  EXPECT_EQ(*s.out->slot.episode_end, 0);
}

TEST(DriveEnv, TwoOverlappingVehiclesCrashFreezeAsObstaclesAndLeaveAfterDelayDone) {
  DriveScene s("drive/intersection", {{"num_agents", "3"}, {"delay_done", "3"}});
  nlohmann::json st = s.made->save_state();
  std::vector<nlohmann::json*> vs;
  for (auto& v : st["vehicles"]) {
    if (!v.is_null()) vs.push_back(&v);
  }
  ASSERT_EQ(vs.size(), 3u);
  // The second vehicle on top of the first, 1 m ahead.
  (*vs[1])["x"] = (*vs[0])["x"].get<double>() + std::cos((*vs[0])["heading"].get<double>());
  (*vs[1])["y"] = (*vs[0])["y"].get<double>() + std::sin((*vs[0])["heading"].get<double>());
  (*vs[1])["heading"] = (*vs[0])["heading"];
  (*vs[1])["lane"] = (*vs[0])["lane"];
  (*vs[1])["route"] = (*vs[0])["route"];
  const int a = (*vs[0])["slot"].get<int>(), b = (*vs[1])["slot"].get<int>(), c = (*vs[2])["slot"].get<int>();
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  for (int k : {a, b}) {
    EXPECT_EQ(s.g().terminated[k], 1) << "slot " << k;
    EXPECT_DOUBLE_EQ(s.g().reward[k], -10.0);
  }
  EXPECT_EQ(s.g().terminated[c], 0);
  EXPECT_NEAR(s.metric("crash_rate"), 2.0 / 3, 1e-12);
  EXPECT_EQ(s.metric("safety"), 2.0);
  // Frozen in the world for delay_done = 3 steps (no respawn while they count), then gone, and
  // one vehicle respawns.
  auto frozen = [&] {
    int n = 0;
    const nlohmann::json state = s.made->save_state();
    for (const auto& v : state["vehicles"]) n += !v.is_null() && !v["active"].get<bool>();
    return n;
  };
  EXPECT_EQ(frozen(), 2);
  s.step();
  s.step();
  EXPECT_EQ(frozen(), 2);
  EXPECT_EQ(s.metric("vehicles"), 3);
  s.step();
  EXPECT_EQ(frozen(), 0);
  EXPECT_EQ(s.metric("vehicles"), 4) << "room for a respawn once they left";
}

TEST(DriveEnv, AVehicleAcrossTheCentreLineIsOutOfTheRoad) {
  OneVehicle s;
  nlohmann::json st = s.state();
  auto& v = s.vehicle(st);
  // Turned a quarter turn: its footprint crosses the lane lines on either side.
  v["heading"] = v["heading"].get<double>() + M_PI / 2;
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  EXPECT_EQ(s.g().terminated[0], 1);
  EXPECT_DOUBLE_EQ(s.g().reward[0], -10.0);
  EXPECT_EQ(s.metric("out_of_road_rate"), 1.0);
}

TEST(DriveEnv, AVehicleIsTruncatedAtItsOwnStepLimitAndFrozen) {
  DriveScene s("drive/intersection", {{"num_agents", "1"}, {"horizon", "5"}});
  s.act(0.0f, 0.0f);
  for (int t = 0; t < 4; ++t) {
    s.step();
    ASSERT_EQ(s.g().truncated[0], 0);
  }
  s.step();
  EXPECT_EQ(s.g().truncated[0], 1);
  EXPECT_EQ(s.g().terminated[0], 0);
  EXPECT_EQ(s.metric("max_step_rate"), 1.0);
  EXPECT_EQ(*s.out->slot.episode_end, 1);
}

TEST(DriveEnv, AnArrivalFreesRoomForOneRespawnInTheSameStepIntoAFreeSlot) {
  DriveScene s("drive/intersection", {{"num_agents", "4"}});
  nlohmann::json st = s.made->save_state();
  std::vector<nlohmann::json*> vs;
  for (auto& v : st["vehicles"]) {
    if (!v.is_null()) vs.push_back(&v);
  }
  ASSERT_EQ(vs.size(), 4u);
  drive_place_before_arrival(*vs[0]);
  const int arriving = (*vs[0])["slot"].get<int>();
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  EXPECT_EQ(s.g().terminated[arriving], 1);
  EXPECT_DOUBLE_EQ(s.g().reward[arriving], 10.0);
  // The arrived vehicle is shown in its slot; the respawned one took the free fifth slot.
  int shown = 0;
  for (int k = 0; k < s.slots(); ++k) shown += s.g().active[k];
  EXPECT_EQ(shown, 5);
  EXPECT_EQ(s.g().active[4], 1);
  EXPECT_EQ(s.g().reward[4], 0.0) << "a new vehicle's first reward";
  EXPECT_EQ(s.metric("vehicles"), 5);
  // At the next step the arrived vehicle's slot is empty.
  s.step();
  EXPECT_EQ(s.g().active[arriving], 0);
}

TEST(DriveEnv, VehiclesThatAllLeaveTheRoadAtOnceEndTheEpisodeAsFrozenOnesCannotRespawn) {
  DriveScene s("drive/intersection", {{"num_agents", "4"}});
  nlohmann::json st = s.made->save_state();
  for (auto& v : st["vehicles"]) {
    if (!v.is_null()) v["heading"] = v["heading"].get<double>() + M_PI / 2;
  }
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  int ended = 0;
  for (int k = 0; k < 4; ++k) ended += s.g().terminated[k];
  EXPECT_EQ(ended, 4);
  EXPECT_EQ(*s.out->slot.episode_end, 1);
  EXPECT_EQ(s.metric("out_of_road_rate"), 1.0);
}

}  // namespace
}  // namespace covey

namespace covey {
namespace {

// The same scene under both versions: where their observations differ and where they do not.
TEST(DriveEnv, TheVersionsDifferInTheShownActionTheSideProjectionAndTheLidarsTurn) {
  DriveScene head("drive/intersection", {{"metadrive_version", "0.4"}});
  DriveScene v025("drive/intersection", {{"metadrive_version", "0.2.5"}});
  // The 0.2.5 car is 4.51 m long, HEAD's 4.515: the same spawn, lidar differs by the length only
  // slightly; compare what does not depend on it.
  const int n = head.obs_size();
  ASSERT_EQ(v025.obs_size(), n);
  for (int k = 0; k < 30; ++k) {
    const float* a = head.g().obs.data() + static_cast<size_t>(k) * n;
    const float* b = v025.g().obs.data() + static_cast<size_t>(k) * n;
    for (int i = 0; i < 9; ++i) EXPECT_FLOAT_EQ(a[i], b[i]) << "slot " << k << " ego value " << i;
    // Checkpoint offsets to the side: left at 0.4, right at 0.2.5, so they sum to 1 unclipped.
    for (int i : {10, 15}) {
      if (a[i] > 0 && a[i] < 1) {
        EXPECT_NEAR(a[i] + b[i], 1.0f, 1e-5) << "slot " << k << " value " << i;
      }
    }
    // Lidar: HEAD's beam j is 0.2.5's beam (72 - j) mod 72 (the other cars' footprints differ by
    // 2.5 mm, so compare to that).
    for (int j = 0; j < 72; ++j) EXPECT_NEAR(a[19 + j], b[19 + (72 - j) % 72], 2e-4) << "slot " << k << " beam " << j;
  }
  // After one step with steering 0.5 and throttle 0.5: 0.4 shows this step's action, 0.2.5 the
  // previous one (none yet: 0.5 each).
  head.act(0.5f, 0.5f);
  v025.act(0.5f, 0.5f);
  head.step();
  v025.step();
  for (int k = 0; k < 30; ++k) {
    if (!head.g().active[k] || !v025.g().active[k]) continue;
    const float* a = head.g().obs.data() + static_cast<size_t>(k) * n;
    const float* b = v025.g().obs.data() + static_cast<size_t>(k) * n;
    EXPECT_FLOAT_EQ(a[5], 0.75f);
    EXPECT_FLOAT_EQ(a[6], 0.75f);
    EXPECT_FLOAT_EQ(b[5], 0.5f);
    EXPECT_FLOAT_EQ(b[6], 0.5f);
    EXPECT_FLOAT_EQ(a[4], (0.5f / 60 + 1) / 2) << "the steering feature: the current action in both";
    EXPECT_FLOAT_EQ(b[4], (0.5f / 60 + 1) / 2);
  }
}

}  // namespace
}  // namespace covey

namespace covey {
namespace {

TEST(DriveEnv, ObservedNeighboursAreTheNearestOthersInTheEgosFrameAndTheEntitySet) {
  DriveScene s("drive/intersection",
               {{"num_agents", "2"}, {"observe_neighbours", "true"}, {"max_neighbours", "2"}, {"neighbour_radius", "20"}});
  EXPECT_EQ(s.obs_size(), 91 + 2 * 7);
  nlohmann::json st = s.made->save_state();
  std::vector<nlohmann::json*> vs;
  for (auto& v : st["vehicles"]) {
    if (!v.is_null()) vs.push_back(&v);
  }
  ASSERT_EQ(vs.size(), 2u);
  // The second vehicle 8 m straight ahead of the first, the same heading.
  const double h = (*vs[0])["heading"].get<double>();
  (*vs[1])["x"] = (*vs[0])["x"].get<double>() + 8 * std::cos(h);
  (*vs[1])["y"] = (*vs[0])["y"].get<double>() + 8 * std::sin(h);
  (*vs[1])["heading"] = h;
  (*vs[1])["lane"] = (*vs[0])["lane"];
  (*vs[1])["route"] = (*vs[0])["route"];
  const int a = (*vs[0])["slot"].get<int>(), b = (*vs[1])["slot"].get<int>();
  s.made->load_state(st);
  s.act(0.0f, 0.0f);  // at rest: nobody moves; the step observes the edited scene
  s.step();
  const float* na = s.g().obs.data() + static_cast<size_t>(a) * s.obs_size() + 91;
  const float* nb = s.g().obs.data() + static_cast<size_t>(b) * s.obs_size() + 91;
  EXPECT_EQ(na[0], 1.0f);
  EXPECT_NEAR(na[1], 0.4f, 1e-5) << "8 m ahead over a 20 m radius";
  EXPECT_NEAR(na[2], 0.0f, 1e-5);
  EXPECT_NEAR(na[5], 1.0f, 1e-6) << "the same heading";
  EXPECT_NEAR(nb[1], -0.4f, 1e-5) << "seen from the front one: behind";
  EXPECT_EQ(na[7], 0.0f) << "no second neighbour";
  // The entity set: entity 0 the neighbour, entity 1 masked.
  const auto& g = s.g();
  EXPECT_EQ(g.entity_mask[static_cast<size_t>(a) * 2], 1);
  EXPECT_EQ(g.entity_mask[static_cast<size_t>(a) * 2 + 1], 0);
  EXPECT_NEAR(g.entities[static_cast<size_t>(a) * 2 * 6], 0.4f, 1e-5);
}

}  // namespace
}  // namespace covey

namespace covey {
namespace {

// Arrival and leaving the road at once: both flags, and the reward is arrival's (its priority).
TEST(DriveEnv, ArrivalOutranksLeavingTheRoadInTheReward) {
  OneVehicle s;
  nlohmann::json st = s.state();
  auto& v = s.vehicle(st);
  drive_place_before_arrival(v);
  v["heading"] = v["heading"].get<double>() + M_PI / 2;  // across the lines, still within 5 m of the end
  s.made->load_state(st);
  s.act(0.0f, 0.0f);
  s.step();
  const auto facts = s.made->step_facts()["vehicles"][0];
  EXPECT_TRUE(facts["arrive_dest"].get<bool>());
  EXPECT_TRUE(facts["out_of_road"].get<bool>());
  EXPECT_DOUBLE_EQ(s.g().reward[0], 10.0);
  EXPECT_EQ(s.metric("success_rate") * s.metric("vehicles"), 1.0);
  EXPECT_EQ(s.metric("out_of_road_rate") * s.metric("vehicles"), 1.0) << "counted in both, as CoPO counts";
}

}  // namespace
}  // namespace covey
