// rescue/grid on hand-built boards: maps, sharing, every reward case and reading, every way a
// flight ends, battery, rescue and delivery, the observation layout, and bad parameters.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/env/registry.h"

namespace covey {
namespace {

using Params = std::map<std::string, std::string>;
constexpr int kW = 5, kH = 5, kCells = kW * kH;
constexpr int kUp = 0, kDown = 1, kLeft = 2, kRescue = 3, kRight = 4, kReturn = 5;

// A 5x5 board with no random items and the given drones; every map starts unknown.
struct Board {
  explicit Board(Params extra = {}, int agents = 1) {
    Params p = {{"width", "5"}, {"height", "5"}, {"agents", std::to_string(agents)}, {"objects", "0"}, {"humans", "0"}};
    for (const auto& [k, v] : extra) p[k] = v;
    factory = std::make_unique<EnvFactory>("rescue/grid", p);
    env = factory->make();
    out = std::make_unique<EnvOutputs>(env->spec());
    actions = std::make_unique<EnvActions>(env->spec());
    env->reset(0, out->slot);
    state = env->save_state();
    state["objects"] = nlohmann::json::array();
    state["humans"] = nlohmann::json::array();
    for (auto& m : state["maps"]) m = std::vector<int>(kCells, -2);
    // A hand-built board: the cells observed are those the maps know, the channel starts empty.
    state.erase("observed");
    state.erase("channel");
  }
  void drone(int i, int x, int y, double battery = 100, bool carrying = false) {
    state["drones"][i] = {{"x", x}, {"y", y}, {"battery", battery}, {"carrying", carrying}, {"active", true}, {"done", false}};
  }
  void known(int i, int x, int y, int code = -1) { state["maps"][i][x * kH + y] = code; }
  // Every cell known but the base corner (0, 0), which the tests' windows never reach: the board
  // is then not mapped, and no move explores.
  void know_all_but_base(int i) {
    for (int c = 1; c < kCells; ++c) state["maps"][i][c] = -1;
  }
  void know_all(int i) {
    for (int c = 0; c < kCells; ++c) state["maps"][i][c] = -1;
  }
  void load() {
    env->load_state(state);
    env->observe(out->slot);
  }
  void step(std::vector<int> a) {
    for (size_t i = 0; i < a.size(); ++i) actions->discrete[0][i] = a[i];
    env->step(actions->slot, out->slot);
  }
  double reward(int i) const { return out->groups[0].reward[i]; }
  bool terminated(int i) const { return out->groups[0].terminated[i] != 0; }
  bool active(int i) const { return out->groups[0].active[i] != 0; }
  float obs(int i, int k) const { return out->groups[0].obs[i * (kCells + 4) + k]; }
  int map(int i, int x, int y) const { return static_cast<int>(obs(i, x * kH + y)); }
  double metric(const std::string& name) const {
    const auto& m = env->spec().metrics;
    for (size_t k = 0; k < m.size(); ++k) {
      if (m[k].name == name) return out->metrics[k];
    }
    ADD_FAILURE() << "no metric " << name;
    return 0;
  }

  std::unique_ptr<EnvFactory> factory;
  std::unique_ptr<Env> env;
  std::unique_ptr<EnvOutputs> out;
  std::unique_ptr<EnvActions> actions;
  nlohmann::json state;
};

TEST(RescueGrid, ObservationIsTheOwnMapThenXYBatteryCarrying) {
  Board b(Params{{"objects", "1"}, {"humans", "1"}});
  EXPECT_EQ(b.env->spec().groups[0].obs_size(), kCells + 4);
  EXPECT_EQ(b.env->spec().groups[0].action_space.n(), 6);
  b.drone(0, 3, 1, 42.5, true);  // carrying the one human
  b.state["humans_found"] = 1;
  b.known(0, 2, 4);
  b.state["objects"] = {{4, 4, 97}};
  b.known(0, 4, 4, 97);
  b.load();
  EXPECT_EQ(b.map(0, 2, 4), -1);    // flat index x * height + y
  EXPECT_EQ(b.map(0, 4, 4), 97);    // a seen object shows its value
  EXPECT_EQ(b.map(0, 0, 0), -2);
  EXPECT_EQ(b.obs(0, kCells), 3.0f);
  EXPECT_EQ(b.obs(0, kCells + 1), 1.0f);
  EXPECT_EQ(b.obs(0, kCells + 2), 42.5f);
  EXPECT_EQ(b.obs(0, kCells + 3), 1.0f);
}

TEST(RescueGrid, AMoveThatShowsUnknownCellsPaysAndMarksTheWindow) {
  Board b;
  b.drone(0, 2, 2);
  b.load();
  b.step({kRight});  // to (3, 2): its window x in 2..4, y in 1..3
  EXPECT_EQ(b.reward(0), 10.0);
  for (int y = 1; y <= 3; ++y) EXPECT_EQ(b.map(0, 4, y), -1);
  EXPECT_EQ(b.map(0, 1, 2), -2);  // outside the new window and never seen
  EXPECT_EQ(b.obs(0, kCells), 3.0f);
  EXPECT_EQ(b.metric("cells_explored"), 9.0);
  EXPECT_FALSE(b.terminated(0));
}

TEST(RescueGrid, AMoveThatShowsNothingNewOrIsBlockedCostsTen) {
  Board b;
  b.drone(0, 2, 2);
  b.know_all_but_base(0);
  b.load();
  b.step({kUp});  // y - 1
  EXPECT_EQ(b.reward(0), -10.0);
  EXPECT_EQ(b.obs(0, kCells + 1), 1.0f);

  Board blocked(Params{{"objects", "1"}});
  blocked.drone(0, 2, 2);
  blocked.state["objects"] = {{2, 3, 5}};
  blocked.load();
  blocked.step({kDown});  // y + 1 is the object
  EXPECT_EQ(blocked.reward(0), -10.0);
  EXPECT_EQ(blocked.obs(0, kCells + 1), 2.0f);  // stayed
}

TEST(RescueGrid, TheThreeReadingsOfTheExploreReward) {
  for (const auto& [reading, expected] : std::vector<std::pair<std::string, double>>{
           {"any_new", 10.0}, {"per_cell", 30.0}, {"visit", -10.0}}) {
    Board b(Params{{"explore_reward_reading", reading}});
    b.drone(0, 2, 2);
    for (int x = 1; x <= 3; ++x) {
      for (int y = 1; y <= 3; ++y) b.known(0, x, y);  // the window it starts in
    }
    b.load();
    b.step({kRight});  // shows 3 new cells; its target (3, 2) was already known
    EXPECT_EQ(b.reward(0), expected) << reading;
  }
  Board visit({{"explore_reward_reading", "visit"}, {"observation_range", "0"}});
  visit.drone(0, 2, 2);
  visit.load();
  visit.step({kLeft});
  EXPECT_EQ(visit.reward(0), 10.0);  // with range 0 the target cell is what is explored
}

TEST(RescueGrid, LeavingTheBoardEndsTheTeamsEpisodeOrOnlyThatDrone) {
  Board b({}, 2);
  b.drone(0, 0, 0);
  b.drone(1, 4, 4);
  b.load();
  b.step({kLeft, kUp});
  EXPECT_EQ(b.reward(0), -10.0);
  EXPECT_TRUE(b.terminated(0));
  EXPECT_TRUE(b.terminated(1));  // team_ends
  EXPECT_EQ(*b.out->slot.episode_end, 1);

  Board alone({{"team_ends", "false"}}, 2);
  alone.drone(0, 0, 0);
  alone.drone(1, 4, 4);
  alone.load();
  alone.step({kLeft, kUp});
  EXPECT_TRUE(alone.terminated(0));
  EXPECT_FALSE(alone.terminated(1));
  EXPECT_EQ(*alone.out->slot.episode_end, 0);
  alone.step({kUp, kUp});
  EXPECT_FALSE(alone.active(0));
  EXPECT_EQ(alone.reward(0), 0.0);
  EXPECT_EQ(alone.obs(0, kCells + 2), 0.0f);  // an inactive slot's observation is zero
  EXPECT_TRUE(alone.active(1));
}

TEST(RescueGrid, TwoDronesOnOneCellOrSwappingCellsCrash) {
  Board same({}, 2);
  same.drone(0, 1, 2);
  same.drone(1, 3, 2);
  same.know_all_but_base(0);
  same.know_all_but_base(1);
  same.load();
  same.step({kRight, kLeft});  // both into (2, 2)
  EXPECT_EQ(same.reward(0), -20.0);  // nothing new (-10) and the crash (-10)
  EXPECT_EQ(same.reward(1), -20.0);
  EXPECT_TRUE(same.terminated(0));

  Board swap({{"team_ends", "false"}}, 3);
  swap.drone(0, 1, 2);
  swap.drone(1, 2, 2);
  swap.drone(2, 4, 4);
  for (int i = 0; i < 3; ++i) swap.know_all_but_base(i);
  swap.load();
  swap.step({kRight, kLeft, kUp});
  EXPECT_TRUE(swap.terminated(0));
  EXPECT_TRUE(swap.terminated(1));
  EXPECT_FALSE(swap.terminated(2));
}

TEST(RescueGrid, BatteryDecaysEachStepAndAnEmptyOneEndsTheFlight) {
  Board b;
  b.drone(0, 2, 2, 1.0);
  b.load();
  b.step({kUp});
  EXPECT_EQ(b.obs(0, kCells + 2), 0.5f);
  EXPECT_FALSE(b.terminated(0));
  b.step({kDown});
  EXPECT_EQ(b.obs(0, kCells + 2), 0.0f);
  EXPECT_TRUE(b.terminated(0));
  EXPECT_EQ(b.metric("battery_left"), 0.0);
}

TEST(RescueGrid, RescuePicksUpAHumanInTheWindowAndTheBaseTakesDelivery) {
  Board b(Params{{"rescue_reward", "5"}, {"delivery_reward", "7"}, {"humans", "1"}});
  b.drone(0, 1, 1);
  b.state["humans"] = {{2, 2, 47}};
  b.load();
  b.step({kRescue});
  EXPECT_EQ(b.reward(0), 5.0);
  EXPECT_EQ(b.obs(0, kCells + 3), 1.0f);
  EXPECT_EQ(b.metric("humans_found"), 1.0);
  b.step({kRescue});  // while carrying
  EXPECT_EQ(b.reward(0), -10.0);
  b.step({kReturn});  // (1, 1) -> (0, 1): the longer axis, x on a tie
  EXPECT_EQ(b.obs(0, kCells), 0.0f);
  EXPECT_EQ(b.obs(0, kCells + 1), 1.0f);
  EXPECT_EQ(b.reward(0), 0.0);
  b.step({kReturn});
  EXPECT_EQ(b.reward(0), 7.0);
  EXPECT_EQ(b.obs(0, kCells + 3), 0.0f);
  EXPECT_EQ(b.metric("humans_delivered"), 1.0);
  b.step({kReturn});  // at the base already
  EXPECT_EQ(b.reward(0), -10.0);

  Board none(Params{{"humans", "1"}});
  none.drone(0, 1, 1);
  none.state["humans"] = {{4, 4, 47}};
  none.load();
  none.step({kRescue});
  EXPECT_EQ(none.reward(0), -10.0);
  EXPECT_EQ(none.obs(0, kCells + 3), 0.0f);
}

TEST(RescueGrid, DronesInRadioRangeMergeTheirMapsOthersDoNot) {
  for (const bool share : {true, false}) {
    Board b({{"share_maps", share ? "true" : "false"}, {"comm_radius", "2"}}, 3);
    b.drone(0, 0, 0);
    b.drone(1, 2, 0);
    b.drone(2, 4, 4);
    b.known(1, 4, 0, -1);
    b.load();
    b.step({kDown, kLeft, kUp});  // (0, 1), (1, 0), (4, 3): 0 and 1 within 2, 2 out of range
    EXPECT_EQ(b.map(0, 4, 0), share ? -1 : -2) << share;  // what drone 1 knew
    EXPECT_EQ(b.map(0, 2, 1), share ? -1 : -2) << share;  // what drone 1 saw this step
    EXPECT_EQ(b.map(1, 0, 2), share ? -1 : -2) << share;  // what drone 0 saw this step
    EXPECT_EQ(b.map(0, 4, 4), -2) << share;               // drone 2 is out of range
    EXPECT_EQ(b.map(2, 0, 0), -2) << share;
  }
}

// Maps travel through the comm layer's channel: a delayed copy arrives later, a lost one never,
// and noise reaches the receiver's map but never the team's figure of what it has observed.
TEST(RescueGrid, MapsCrossTheChannelWithItsDelayLossAndNoise) {
  auto two_in_range = [](Params p) {
    auto b = std::make_unique<Board>(p, 2);
    b->drone(0, 0, 0);
    b->drone(1, 2, 0);
    b->known(1, 4, 4, -1);
    b->load();
    return b;
  };
  {
    auto b = two_in_range({{"comm_delay", "1"}});
    b->step({kDown, kDown});
    EXPECT_EQ(b->map(0, 4, 4), -2);  // the first copy is on its way
    b->step({kUp, kUp});
    EXPECT_EQ(b->map(0, 4, 4), -1);  // and arrives a step later
  }
  for (const char* fill : {"last", "zeros"}) {
    auto b = two_in_range({{"comm_drop", "1"}, {"comm_drop_fill", fill}});
    b->step({kDown, kDown});
    b->step({kUp, kUp});
    EXPECT_EQ(b->map(0, 4, 4), -2) << fill;  // every copy lost: nothing learned, zeros included
    EXPECT_EQ(b->map(0, 3, 0), -2) << fill;
  }
  {
    auto b = two_in_range({{"comm_noise", "gaussian"}, {"comm_noise_scale", "0.05"}});
    b->step({kDown, kDown});
    EXPECT_EQ(b->map(0, 4, 4), -1);  // small noise rounds away
    EXPECT_EQ(b->map(0, 3, 1), -1);
  }
  // Heavy noise: the receiver's map holds what nobody saw, the team's figure does not move.
  auto noisy = two_in_range({{"comm_noise", "laplace"}, {"comm_noise_scale", "30"}});
  auto alone = two_in_range({{"share_maps", "false"}});
  int invented = 0;
  for (int t = 0; t < 3; ++t) {
    noisy->step({kDown, kDown});
    alone->step({kDown, kDown});
    EXPECT_EQ(noisy->metric("cells_explored"), alone->metric("cells_explored")) << t;
  }
  for (int x = 0; x < kW; ++x) {
    for (int y = 0; y < kH; ++y) invented += noisy->map(0, x, y) > 0;  // an item on an empty board
  }
  EXPECT_GT(invented, 0);
}

TEST(RescueGrid, NeighboursInRadioRangeEndTheObservationAndFormTheEntitySet) {
  Board b({{"observe_neighbours", "true"}, {"comm_radius", "2"}}, 3);
  const auto& g = b.env->spec().groups[0];
  const int obs = kCells + 4 + 3 * 2;
  ASSERT_EQ(g.obs_size(), obs);
  ASSERT_EQ(g.entities.max_entities, 3);
  b.drone(0, 1, 1, 80);
  b.drone(1, 3, 0);  // dx 2, dy -1 from drone 0: in range
  b.drone(2, 4, 4);  // out of drone 0's range, in drone 1's? dx 1, dy 4: no
  b.load();
  EnvOutputs with_entities(b.env->spec(), true);
  b.env->observe(with_entities.slot);
  const GroupOutputs& o = with_entities.slot.groups[0];
  const float* n0 = o.obs + kCells + 4;
  EXPECT_EQ(std::vector<float>(n0, n0 + 6), (std::vector<float>{1, 2, -1, 0, 0, 0}));
  const float* n2 = o.obs + 2 * obs + kCells + 4;
  EXPECT_EQ(std::vector<float>(n2, n2 + 6), (std::vector<float>{0, 0, 0, 0, 0, 0}));
  // Drone 0's set: itself (x, y, battery, carrying), drone 1 at its offset, drone 2 masked.
  const float* e0 = o.entities;
  EXPECT_EQ(std::vector<float>(e0, e0 + 12), (std::vector<float>{1, 1, 80, 0, 2, -1, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(std::vector<int>(o.entity_mask, o.entity_mask + 3), (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(std::vector<int>(o.entity_kind, o.entity_kind + 3), (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(std::vector<int>(o.entity_mask + 6, o.entity_mask + 9), (std::vector<int>{1, 0, 0}));
}

// The last episode's ended flights must not keep a drone out of the exchange at the next reset.
TEST(RescueGrid, AResetSharesMapsWhateverEndedTheLastEpisode) {
  Board b({{"width", "2"}, {"height", "3"}, {"observation_range", "0"}}, 2);
  b.state["maps"] = {std::vector<int>(6, -2), std::vector<int>(6, -2)};
  b.drone(0, 0, 0);
  b.drone(1, 0, 2);
  b.load();
  b.step({kDown, kUp});  // both onto (0, 1): a crash ends the episode
  ASSERT_EQ(*b.out->slot.episode_end, 1);
  b.env->reset(3, b.out->slot);
  const float* o = b.out->slot.groups[0].obs;
  for (int c = 0; c < 6; ++c) EXPECT_EQ(o[c], o[6 + 4 + c]) << "cell " << c;  // both maps merged
}

TEST(RescueGrid, TheCommRadiusMetricDecidesWhoIsInRange) {
  for (const auto& [metric, in_range] :
       std::vector<std::pair<std::string, bool>>{{"chebyshev", true}, {"manhattan", false}, {"euclidean", false}}) {
    Board b({{"comm_radius", "2"}, {"comm_metric", metric}}, 2);
    b.drone(0, 0, 0);
    b.drone(1, 2, 2);  // after the moves below: (0, 1) and (2, 3), dx 2, dy 2
    b.known(1, 4, 4);
    b.load();
    b.step({kDown, kDown});
    EXPECT_EQ(b.map(0, 4, 4), in_range ? -1 : -2) << metric;
  }
}

TEST(RescueGrid, MappingTheWholeBoardPaysEveryDroneAndEndsTheEpisode) {
  Board b({}, 2);
  b.drone(0, 2, 2);
  b.drone(1, 0, 4);
  b.know_all(0);
  for (int y = 0; y < kH; ++y) b.state["maps"][0][4 * kH + y] = -2;  // column x = 4 unknown to 0
  b.know_all(1);
  for (int y = 0; y < kH; ++y) b.state["maps"][1][4 * kH + y] = -2;
  b.load();
  EXPECT_EQ(b.metric("cells_explored"), 20.0);
  b.step({kRight, kUp});  // drone 0 sees (4, 1..3); (4, 0) and (4, 4) stay unknown
  EXPECT_EQ(b.metric("converged"), 0.0);
  b.step({kDown, kUp});   // (3, 3) sees (4, 4); drone 1 never sees x = 4
  EXPECT_EQ(b.metric("converged"), 0.0);
  b.step({kUp, kUp});
  b.step({kUp, kUp});     // (3, 1): sees (4, 0): the board is mapped
  EXPECT_EQ(b.metric("converged"), 1.0);
  EXPECT_EQ(b.metric("exploration_rate"), 1.0);
  EXPECT_EQ(b.reward(0), 110.0);
  EXPECT_TRUE(b.terminated(1));
  EXPECT_EQ(*b.out->slot.episode_end, 1);
}

TEST(RescueGrid, CompletionCanAskForEveryHumanHome) {
  Board b(Params{{"completion_requires_rescue", "true"}, {"humans", "1"}});
  b.drone(0, 1, 0, 100, false);
  b.state["humans"] = {{2, 0, 12}};
  b.know_all(0);
  b.state["maps"][0][2 * kH + 0] = 12;
  b.load();
  b.step({kRescue});
  EXPECT_EQ(b.metric("converged"), 0.0);
  EXPECT_FALSE(b.terminated(0));
  b.step({kReturn});
  EXPECT_EQ(b.metric("humans_delivered"), 1.0);
  EXPECT_EQ(b.metric("converged"), 1.0);
  EXPECT_EQ(b.reward(0), 100.0);
}

TEST(RescueGrid, AResetPlacesItemsOnDistinctCellsOffTheBaseAndDronesOnFreeCells) {
  EnvFactory factory("rescue/grid", {{"agents", "3"}});
  auto env = factory.make();
  EnvOutputs out(env->spec());
  for (uint64_t seed = 0; seed < 50; ++seed) {
    env->reset(seed, out.slot);
    const auto s = env->save_state();
    std::set<std::pair<int, int>> items;
    for (const char* key : {"objects", "humans"}) {
      ASSERT_EQ(s[key].size(), 3u);
      for (const auto& it : s[key]) {
        EXPECT_TRUE(items.insert({it[0].get<int>(), it[1].get<int>()}).second);
        EXPECT_FALSE(it[0] == 0 && it[1] == 0);
        EXPECT_GE(it[2].get<int>(), 1);
        EXPECT_LE(it[2].get<int>(), 99);
      }
    }
    std::set<std::pair<int, int>> drones;
    for (const auto& d : s["drones"]) {
      EXPECT_TRUE(drones.insert({d["x"].get<int>(), d["y"].get<int>()}).second);
      EXPECT_FALSE(items.count({d["x"].get<int>(), d["y"].get<int>()}));
    }
  }
  env->reset(7, out.slot);
  const auto first = env->save_state();
  env->reset(7, out.slot);
  EXPECT_EQ(env->save_state(), first);
}

TEST(RescueGrid, BadParametersAndStatesNameTheFieldAndTheRange) {
  EXPECT_THROW(EnvFactory("rescue/grid", {{"width", "2"}, {"height", "2"}, {"objects", "2"}, {"humans", "2"}}).make(),
               InputError);
  EXPECT_THROW(EnvFactory("rescue/grid", {{"width", "3"}, {"height", "3"}, {"agents", "4"}}).make(), InputError);
  EXPECT_THROW(EnvFactory("rescue/grid", {{"observation_range", "-1"}}), InputError);
  EXPECT_THROW(EnvFactory("rescue/grid", {{"explore_reward_reading", "seen"}}), InputError);
  try {
    EnvFactory("rescue/grid", {{"width", "2"}, {"height", "2"}, {"objects", "2"}, {"humans", "2"}}).make();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objects=2"), std::string::npos) << e.what();
  }
  Board b;
  b.drone(0, 9, 0);
  EXPECT_THROW(b.env->load_state(b.state), InputError);
  Board count;
  count.state["humans"] = {{2, 2, 5}};  // the env has no human to place
  EXPECT_THROW(count.env->load_state(count.state), InputError);
}

}  // namespace
}  // namespace covey
