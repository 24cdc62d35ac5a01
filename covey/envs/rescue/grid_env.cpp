// rescue/grid — UAV search and rescue on a grid: drones with limited sight and battery map an
// unknown board, share their maps within radio range, and carry people home. Every rule, every
// parameter and every reading of the study it follows is in docs/envs/rescue.md; the comments here
// say only why the code does what it does.
//
// One step, in this order (every agent's action read against the world at the step's start):
//  1. rescues, in agent order (two drones reaching for one human: the lower index gets it);
//  2. moves (up, down, left, right, return-to-base) to their target cells, all at once; a move
//     off the board leaves it (a terminal event), a move into an object is blocked;
//  3. every drone on the board spends battery_decay and observes its window, which becomes
//     known in its own map; move rewards are judged on what that drone alone did not know;
//  4. a carrying drone on the base delivers its human;
//  5. crashes (two drones on one cell, or two that swapped cells), empty batteries;
//  6. map sharing between drones within comm_radius (one hop, from the maps before sharing),
//     each map a message through a comm::Channel, so comm_noise, comm_delay and comm_drop apply;
//  7. completion: the drones together have observed the whole board (and, when asked, every
//     human is home).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"
#include "covey/core/random.h"
#include "covey/comm/channel.h"
#include "covey/comm/shared_observations.h"
#include "covey/env/entities.h"
#include "covey/env/registry.h"

namespace covey::rescue {
namespace {

constexpr int32_t kUnknown = -2;
constexpr int32_t kExplored = -1;
enum class Cell : uint8_t { kFree = 0, kObject = 1, kHuman = 2 };
enum Action : int32_t { kUp = 0, kDown = 1, kLeft = 2, kRescue = 3, kRight = 4, kReturn = 5, kNoop = 6 };
enum class Explore { kAnyNew, kPerCell, kVisit };
enum class Metric { kChebyshev, kManhattan, kEuclidean };

struct Drone {
  int64_t x = 0, y = 0;
  double battery = 0;
  bool carrying = false;
  bool active = true;  // shown in the last output (an ended flight is shown once, as it ended)
  bool done = false;   // its flight ended in the last step: inactive from the next one on
};

// Metric order in the spec.
enum MetricIndex { kCellsExplored, kSteps, kHumansFound, kHumansDelivered, kConverged, kExplorationRate, kBatteryLeft };

class GridRescue final : public Env {
 public:
  explicit GridRescue(const ParamValues& p)
      : width_(p.get_int("width")),
        height_(p.get_int("height")),
        agents_(p.get_int("agents")),
        objects_(p.get_int("objects")),
        humans_(p.get_int("humans")),
        capacity_(p.get_double("battery")),
        decay_(p.get_double("battery_decay")),
        range_(p.get_int("observation_range")),
        radius_(p.get_double("comm_radius")),
        share_(p.get_bool("share_maps")),
        noop_(p.get_bool("noop_action")),
        team_ends_(p.get_bool("team_ends")),
        normalize_(p.get_bool("normalize_obs")),
        requires_rescue_(p.get_bool("completion_requires_rescue")),
        neighbours_(p.get_bool("observe_neighbours")),
        value_min_(p.get_int("item_value_min")),
        value_max_(p.get_int("item_value_max")),
        max_steps_(p.get_int("max_steps")),
        explore_reward_(p.get_double("explore_reward")),
        invalid_penalty_(p.get_double("invalid_penalty")),
        leave_penalty_(p.get_double("leave_penalty")),
        crash_penalty_(p.get_double("crash_penalty")),
        rescue_reward_(p.get_double("rescue_reward")),
        delivery_reward_(p.get_double("delivery_reward")),
        completion_reward_(p.get_double("completion_reward")),
        channel_(comm::channel_config(p), static_cast<int>(agents_), static_cast<int>(width_ * height_)),
        entities_(neighbour_entities(agents_, width_ * height_)) {
    const std::string reading = p.get_choice("explore_reward_reading");
    explore_ = reading == "any_new" ? Explore::kAnyNew : reading == "per_cell" ? Explore::kPerCell : Explore::kVisit;
    const std::string metric = p.get_choice("comm_metric");
    metric_ = metric == "chebyshev" ? Metric::kChebyshev : metric == "manhattan" ? Metric::kManhattan : Metric::kEuclidean;
    const int64_t cells = width_ * height_;
    // Items never lie on the base, drones start on cells without items.
    if (objects_ + humans_ > cells - 1) {
      throw InputError("env rescue/grid: objects=" + std::to_string(objects_) + " + humans=" + std::to_string(humans_) +
                       " do not fit on the " + std::to_string(cells - 1) + " cells of a " + std::to_string(width_) +
                       "x" + std::to_string(height_) + " board besides the base (at most " +
                       std::to_string(cells - 1) + ")");
    }
    if (agents_ > cells - objects_ - humans_) {
      throw InputError("env rescue/grid: agents=" + std::to_string(agents_) + " need distinct free cells: at most " +
                       std::to_string(cells - objects_ - humans_) + " on this board with its items");
    }
    if (value_min_ > value_max_) {
      throw InputError("env rescue/grid: item_value_min=" + std::to_string(value_min_) + " is above item_value_max=" +
                       std::to_string(value_max_));
    }
    spec_.name = "rescue/grid";
    AgentGroup g;
    g.name = "uav";
    for (int64_t i = 0; i < agents_; ++i) g.agents.push_back("uav_" + std::to_string(i));
    g.obs_shape = {obs_size()};
    g.obs_scale = obs_scale();
    if (neighbours_) g.entities = entities_.spec_with_scales(g.obs_scale);
    g.action_space = Space::discrete(noop_ ? 7 : 6);
    spec_.groups.push_back(g);
    spec_.safety = {{}, "none: drones cannot collide or leave the board, and an empty battery ends a flight as the "
                        "study's rules say"};
    spec_.state_shape = {2 * cells + 5 * agents_};
    spec_.episode_limit = max_steps_;
    spec_.position_dim = 2;
    spec_.metrics = {{"cells_explored", "cells known to the team (the union of the drones' maps)"},
                     {"steps", "steps taken in the episode"},
                     {"humans_found", "humans picked up"},
                     {"humans_delivered", "humans carried to the base"},
                     {"converged", "1 when the team mapped the whole board (and delivered every human, when asked)"},
                     {"exploration_rate", "cells_explored over the board's cells"},
                     {"battery_left", "the drones' mean battery"}};
    kind_.assign(static_cast<size_t>(cells), Cell::kFree);
    value_.assign(static_cast<size_t>(cells), 0);
    drones_.resize(static_cast<size_t>(agents_));
    maps_.assign(static_cast<size_t>(agents_), std::vector<int32_t>(static_cast<size_t>(cells), kUnknown));
    observed_.assign(static_cast<size_t>(cells), 0);
    sent_.assign(static_cast<size_t>(agents_ * cells), 0.0f);
    senders_.assign(static_cast<size_t>(agents_ * slots()), -1);
    received_.assign(static_cast<size_t>(agents_ * slots() * cells), 0.0f);
    received_mask_.assign(static_cast<size_t>(agents_ * slots()), 0);
    reward_.assign(static_cast<size_t>(agents_), 0.0);
    ended_.assign(static_cast<size_t>(agents_), 0);
    target_.resize(static_cast<size_t>(agents_));
  }

  const EnvSpec& spec() const override { return spec_; }

  void reset(uint64_t seed, const OutputSlot& out) override {
    FastRandom random(seed);
    const int64_t cells = width_ * height_;
    std::fill(kind_.begin(), kind_.end(), Cell::kFree);
    std::fill(value_.begin(), value_.end(), 0);
    // Items on distinct cells other than the base (cell 0), drawn by rejection.
    auto place_item = [&](Cell kind) {
      while (true) {
        const int64_t c = 1 + random.integer_below(cells - 1);
        if (kind_[c] != Cell::kFree) continue;
        kind_[c] = kind;
        value_[c] = static_cast<int32_t>(value_min_ + random.integer_below(value_max_ - value_min_ + 1));
        return;
      }
    };
    for (int64_t k = 0; k < objects_; ++k) place_item(Cell::kObject);
    for (int64_t k = 0; k < humans_; ++k) place_item(Cell::kHuman);
    for (size_t i = 0; i < drones_.size(); ++i) {
      while (true) {
        const int64_t c = random.integer_below(cells);
        if (kind_[c] != Cell::kFree || occupied(c, i)) continue;
        drones_[i] = {c / height_, c % height_, capacity_, false, true, false};
        break;
      }
    }
    for (auto& m : maps_) std::fill(m.begin(), m.end(), kUnknown);
    std::fill(observed_.begin(), observed_.end(), 0);
    observed_count_ = 0;
    std::fill(ended_.begin(), ended_.end(), 0);  // the last episode's ends must not keep a drone from sharing
    // Its own stream: observation sharing (comm_topology) reseeds its channel from `seed` itself.
    channel_.reset(seed ^ 0x6d61702d6368616eULL);
    steps_ = found_ = delivered_ = 0;
    converged_ = false;
    for (size_t i = 0; i < drones_.size(); ++i) observe_window(i);
    if (share_) share_maps();
    std::fill(reward_.begin(), reward_.end(), 0.0);
    observe(out);
  }

  void step(const ActionSlot& actions, const OutputSlot& out) override {
    const int32_t* a = actions[0].discrete;
    const int64_t cells = width_ * height_;
    std::fill(reward_.begin(), reward_.end(), 0.0);
    std::fill(ended_.begin(), ended_.end(), 0);
    for (Drone& d : drones_) {
      if (d.done) d.active = d.done = false;
    }
    // 1. Rescues.
    for (size_t i = 0; i < drones_.size(); ++i) {
      if (!drones_[i].active || a[i] != kRescue) continue;
      const int64_t c = drones_[i].carrying ? -1 : human_in_window(drones_[i]);
      if (c < 0) {
        reward_[i] += invalid_penalty_;
        continue;
      }
      kind_[c] = Cell::kFree;
      value_[c] = 0;
      drones_[i].carrying = true;
      ++found_;
      reward_[i] += rescue_reward_;
    }
    // 2. Moves, judged against the board at the step's start.
    before_ = drones_;  // copies into kept capacity: no allocation
    const std::vector<Drone>& before = before_;
    for (size_t i = 0; i < drones_.size(); ++i) {
      Drone& d = drones_[i];
      target_[i] = {-1, false};
      if (!d.active) continue;
      int64_t tx = d.x, ty = d.y;
      if (a[i] == kUp || a[i] == kDown || a[i] == kLeft || a[i] == kRight) {
        tx += a[i] == kRight ? 1 : a[i] == kLeft ? -1 : 0;
        ty += a[i] == kDown ? 1 : a[i] == kUp ? -1 : 0;
        if (tx < 0 || ty < 0 || tx >= width_ || ty >= height_) {
          reward_[i] += leave_penalty_;
          ended_[i] = 1;
          continue;
        }
        if (kind_[tx * height_ + ty] == Cell::kObject) {
          reward_[i] += invalid_penalty_;
          continue;
        }
        target_[i] = {tx * height_ + ty, true};
      } else if (a[i] == kReturn) {
        if (d.x == 0 && d.y == 0) {
          reward_[i] += invalid_penalty_;
          continue;
        }
        const int64_t c = step_toward_base(d);
        if (c >= 0) target_[i] = {c, false};
        continue;
      }
    }
    for (size_t i = 0; i < drones_.size(); ++i) {
      if (target_[i].cell < 0) continue;
      drones_[i].x = target_[i].cell / height_;
      drones_[i].y = target_[i].cell % height_;
    }
    // 3. Battery and observation; move rewards on what this drone did not know.
    for (size_t i = 0; i < drones_.size(); ++i) {
      Drone& d = drones_[i];
      if (!d.active || ended_[i]) continue;
      d.battery = std::max(0.0, d.battery - decay_);
      const int64_t here = d.x * height_ + d.y;
      const bool unknown_target = maps_[i][here] == kUnknown;
      const int64_t fresh = observe_window(i);
      if (target_[i].cell >= 0 && target_[i].judged) {
        const bool explored = explore_ == Explore::kVisit ? unknown_target : fresh > 0;
        if (!explored) {
          reward_[i] += invalid_penalty_;
        } else {
          reward_[i] += explore_ == Explore::kPerCell ? explore_reward_ * static_cast<double>(fresh) : explore_reward_;
        }
      }
      // 4. Delivery.
      if (d.carrying && d.x == 0 && d.y == 0) {
        d.carrying = false;
        ++delivered_;
        reward_[i] += delivery_reward_;
      }
    }
    // 5. Crashes and empty batteries.
    for (size_t i = 0; i < drones_.size(); ++i) {
      if (!drones_[i].active || ended_[i]) continue;
      for (size_t j = i + 1; j < drones_.size(); ++j) {
        if (!drones_[j].active || ended_[j]) continue;
        const bool same = drones_[i].x == drones_[j].x && drones_[i].y == drones_[j].y;
        const bool swapped = drones_[i].x == before[j].x && drones_[i].y == before[j].y &&
                             drones_[j].x == before[i].x && drones_[j].y == before[i].y && !same;
        if (same || swapped) {
          reward_[i] += crash_penalty_;
          reward_[j] += crash_penalty_;
          ended_[i] = ended_[j] = 1;
        }
      }
    }
    for (size_t i = 0; i < drones_.size(); ++i) {
      if (drones_[i].active && !ended_[i] && drones_[i].battery <= 0.0) ended_[i] = 1;
    }
    // 6. Sharing, among drones still flying.
    if (share_) share_maps();
    // 7. Completion.
    ++steps_;
    const bool complete = team_observed() == cells && (!requires_rescue_ || every_human_home());
    if (complete) {
      converged_ = true;
      for (size_t i = 0; i < drones_.size(); ++i) {
        if (drones_[i].active) reward_[i] += completion_reward_;
      }
    }
    bool any_end = false;
    for (size_t i = 0; i < drones_.size(); ++i) any_end = any_end || (drones_[i].active && ended_[i]);
    const bool team_over = complete || (team_ends_ && any_end);
    const bool truncate = !team_over && steps_ >= max_steps_;
    const GroupOutputs& g = out.groups[0];
    bool all_done = true;
    for (size_t i = 0; i < drones_.size(); ++i) {
      Drone& d = drones_[i];
      g.reward[i] = d.active ? reward_[i] : 0.0;
      g.terminated[i] = d.active && (team_over || ended_[i]);
      g.truncated[i] = d.active && !g.terminated[i] && truncate;
      if (g.terminated[i] || g.truncated[i]) d.done = true;
      all_done = all_done && (!d.active || d.done);
    }
    observe(out);
    *out.episode_end = all_done ? 1 : 0;
  }

  void observe(const OutputSlot& out) const override { write_outputs(out); }

  nlohmann::json save_state() const override {
    nlohmann::json objects = nlohmann::json::array(), humans = nlohmann::json::array(), drones = nlohmann::json::array();
    for (int64_t c = 0; c < width_ * height_; ++c) {
      if (kind_[c] == Cell::kObject) objects.push_back({c / height_, c % height_, value_[c]});
      if (kind_[c] == Cell::kHuman) humans.push_back({c / height_, c % height_, value_[c]});
    }
    for (const Drone& d : drones_) {
      drones.push_back({{"x", d.x},
                        {"y", d.y},
                        {"battery", d.battery},
                        {"carrying", d.carrying},
                        {"active", d.active},
                        {"done", d.done}});
    }
    return {{"width", width_},
            {"height", height_},
            {"objects", objects},
            {"humans", humans},
            {"drones", drones},
            {"maps", maps_},
            {"observed", observed_},
            {"channel", channel_.save_state()},
            {"steps", steps_},
            {"humans_found", found_},
            {"humans_delivered", delivered_},
            {"converged", converged_}};
  }

  // The state and what covey/envs/rescue/draw.js draws beyond it: the window, the radio range,
  // the full battery.
  nlohmann::json frame() const override {
    nlohmann::json f = save_state();
    f.erase("channel");  // the links' queues and generators: nothing to draw
    f["observation_range"] = range_;
    f["comm_radius"] = radius_;
    f["comm_metric"] = metric_ == Metric::kChebyshev   ? "chebyshev"
                       : metric_ == Metric::kManhattan ? "manhattan"
                                                       : "euclidean";
    f["battery_capacity"] = capacity_;
    return f;
  }

  void load_state(const nlohmann::json& s) override {
    const int64_t w = json_integer(json_field(s, "width", "state"), "state.width");
    const int64_t h = json_integer(json_field(s, "height", "state"), "state.height");
    if (w != width_ || h != height_) {
      throw InputError("state: a " + std::to_string(w) + "x" + std::to_string(h) + " board, the env's is " +
                       std::to_string(width_) + "x" + std::to_string(height_));
    }
    const int64_t cells = width_ * height_;
    std::vector<Cell> kind(static_cast<size_t>(cells), Cell::kFree);
    std::vector<int32_t> value(static_cast<size_t>(cells), 0);
    auto read_items = [&](const char* key, Cell k) {
      const std::string where = std::string("state.") + key;
      for (const auto& item : json_array(json_field(s, key, "state"), where)) {
        const auto& xyv = json_array(item, where + "[]");
        if (xyv.size() != 3) throw InputError(where + "[] must be [x, y, value]");
        const int64_t x = json_integer(xyv[0], where + "[].x"), y = json_integer(xyv[1], where + "[].y");
        const int64_t v = json_integer(xyv[2], where + "[].value");
        if (x < 0 || y < 0 || x >= width_ || y >= height_) {
          throw InputError(where + ": cell (" + std::to_string(x) + ", " + std::to_string(y) + ") is off the board");
        }
        if (v < 1) throw InputError(where + ": value " + std::to_string(v) + " must be a positive integer");
        if (kind[x * height_ + y] != Cell::kFree) {
          throw InputError(where + ": cell (" + std::to_string(x) + ", " + std::to_string(y) + ") holds two items");
        }
        kind[x * height_ + y] = k;
        value[x * height_ + y] = static_cast<int32_t>(v);
      }
    };
    read_items("objects", Cell::kObject);
    read_items("humans", Cell::kHuman);
    const auto& drones = json_array(json_field(s, "drones", "state"), "state.drones");
    if (static_cast<int64_t>(drones.size()) != agents_) {
      throw InputError("state.drones: " + std::to_string(drones.size()) + " drones, the env has " +
                       std::to_string(agents_));
    }
    std::vector<Drone> ds;
    for (const auto& dj : drones) {
      Drone d;
      d.x = json_integer(json_field(dj, "x", "state.drones[]"), "state.drones[].x");
      d.y = json_integer(json_field(dj, "y", "state.drones[]"), "state.drones[].y");
      d.battery = json_number(json_field(dj, "battery", "state.drones[]"), "state.drones[].battery");
      d.carrying = json_bool(json_field(dj, "carrying", "state.drones[]"), "state.drones[].carrying");
      d.active = json_bool(json_field(dj, "active", "state.drones[]"), "state.drones[].active");
      d.done = json_bool(json_field(dj, "done", "state.drones[]"), "state.drones[].done");
      if (d.done && !d.active) throw InputError("state.drones[].done: an inactive drone's flight cannot end again");
      if (d.x < 0 || d.y < 0 || d.x >= width_ || d.y >= height_) {
        throw InputError("state.drones[]: cell (" + std::to_string(d.x) + ", " + std::to_string(d.y) + ") is off the board");
      }
      if (!(d.battery >= 0 && d.battery <= capacity_)) {
        throw InputError("state.drones[].battery = " + std::to_string(d.battery) + " is outside [0, " +
                         std::to_string(capacity_) + "]");
      }
      ds.push_back(d);
    }
    const auto& maps = json_array(json_field(s, "maps", "state"), "state.maps");
    if (static_cast<int64_t>(maps.size()) != agents_) throw InputError("state.maps must hold one map per drone");
    std::vector<std::vector<int32_t>> ms;
    for (const auto& mj : maps) {
      const auto& cellsj = json_array(mj, "state.maps[]");
      if (static_cast<int64_t>(cellsj.size()) != cells) {
        throw InputError("state.maps[] must hold " + std::to_string(cells) + " cells, got " + std::to_string(cellsj.size()));
      }
      std::vector<int32_t> m;
      for (const auto& c : cellsj) {
        const int64_t v = json_integer(c, "state.maps[][]");
        if (v < kUnknown || v == 0) throw InputError("state.maps[][] = " + std::to_string(v) + ": -2, -1 or an item's value");
        m.push_back(static_cast<int32_t>(v));
      }
      ms.push_back(std::move(m));
    }
    const int64_t steps = json_integer(json_field(s, "steps", "state"), "state.steps");
    const int64_t found = json_integer(json_field(s, "humans_found", "state"), "state.humans_found");
    const int64_t delivered = json_integer(json_field(s, "humans_delivered", "state"), "state.humans_delivered");
    if (steps < 0 || steps >= max_steps_) throw InputError("state.steps must be in [0, max_steps)");
    if (found < 0 || delivered < 0 || delivered > found) {
      throw InputError("state: humans_delivered must be in [0, humans_found]");
    }
    // Objects never move; every human is on the board, aboard a drone, or delivered.
    const auto on_board = [&](Cell k) { return std::count(kind.begin(), kind.end(), k); };
    if (on_board(Cell::kObject) != objects_) {
      throw InputError("state.objects: " + std::to_string(on_board(Cell::kObject)) + " objects, the env has " +
                       std::to_string(objects_));
    }
    if (on_board(Cell::kHuman) + found != humans_) {
      throw InputError("state.humans: " + std::to_string(on_board(Cell::kHuman)) + " on the board and humans_found=" +
                       std::to_string(found) + " do not add up to the env's " + std::to_string(humans_));
    }
    const auto carried = std::count_if(ds.begin(), ds.end(), [](const Drone& d) { return d.carrying; });
    if (carried != found - delivered) {
      throw InputError("state.drones[].carrying: " + std::to_string(carried) + " drones carry, but humans_found - "
                       "humans_delivered = " + std::to_string(found - delivered));
    }
    const bool converged = json_bool(json_field(s, "converged", "state"), "state.converged");
    // Optional, for a hand-written state: the cells observed are then those the maps know (what a
    // clean channel leaves), and the channel starts empty.
    std::vector<uint8_t> observed(static_cast<size_t>(cells), 0);
    if (s.contains("observed")) {
      const auto& oj = json_array(s["observed"], "state.observed");
      if (static_cast<int64_t>(oj.size()) != cells) {
        throw InputError("state.observed must hold " + std::to_string(cells) + " cells, got " + std::to_string(oj.size()));
      }
      for (int64_t c = 0; c < cells; ++c) {
        const int64_t v = json_integer(oj[c], "state.observed[]");
        if (v != 0 && v != 1) throw InputError("state.observed[] = " + std::to_string(v) + ": 0 or 1");
        observed[c] = static_cast<uint8_t>(v);
      }
    } else {
      for (const auto& m : ms) {
        for (int64_t c = 0; c < cells; ++c) observed[c] = observed[c] || m[c] != kUnknown;
      }
    }
    comm::Channel channel = channel_;
    if (s.contains("channel")) {
      channel.load_state(s["channel"]);
    } else {
      channel.reset(0);
    }
    kind_ = std::move(kind);
    value_ = std::move(value);
    drones_ = std::move(ds);
    maps_ = std::move(ms);
    observed_ = std::move(observed);
    observed_count_ = std::count(observed_.begin(), observed_.end(), uint8_t{1});
    channel_ = std::move(channel);
    steps_ = steps;
    found_ = found;
    delivered_ = delivered;
    converged_ = converged;
  }

 private:
  struct Target {
    int64_t cell = -1;    // where the drone moves this step; -1: it stays
    bool judged = false;  // an up/down/left/right move, rewarded by what it explores
  };

  bool occupied(int64_t c, size_t upto) const {
    for (size_t j = 0; j < upto; ++j) {
      if (drones_[j].x * height_ + drones_[j].y == c) return true;
    }
    return false;
  }

  // The first human (x-major scan) within the drone's window, or -1.
  int64_t human_in_window(const Drone& d) const {
    for (int64_t x = std::max<int64_t>(0, d.x - range_); x <= std::min(width_ - 1, d.x + range_); ++x) {
      for (int64_t y = std::max<int64_t>(0, d.y - range_); y <= std::min(height_ - 1, d.y + range_); ++y) {
        if (kind_[x * height_ + y] == Cell::kHuman) return x * height_ + y;
      }
    }
    return -1;
  }

  // The drone's window becomes known in its map; returns how many of its cells were unknown.
  int64_t observe_window(size_t i) {
    const Drone& d = drones_[i];
    int64_t fresh = 0;
    for (int64_t x = std::max<int64_t>(0, d.x - range_); x <= std::min(width_ - 1, d.x + range_); ++x) {
      for (int64_t y = std::max<int64_t>(0, d.y - range_); y <= std::min(height_ - 1, d.y + range_); ++y) {
        const int64_t c = x * height_ + y;
        if (maps_[i][c] == kUnknown) ++fresh;
        maps_[i][c] = kind_[c] == Cell::kFree ? kExplored : value_[c];
        observed_count_ += observed_[c] == 0;
        observed_[c] = 1;
      }
    }
    return fresh;
  }

  // One cell toward the base along the longer axis (x on a tie), the other axis when an object
  // blocks it; -1 when both are blocked.
  int64_t step_toward_base(const Drone& d) const {
    const bool x_first = d.x >= d.y;
    for (int k = 0; k < 2; ++k) {
      const bool along_x = (k == 0) == x_first;
      const int64_t x = along_x ? d.x - (d.x > 0 ? 1 : 0) : d.x;
      const int64_t y = along_x ? d.y : d.y - (d.y > 0 ? 1 : 0);
      if (x == d.x && y == d.y) continue;
      if (kind_[x * height_ + y] != Cell::kObject) return x * height_ + y;
    }
    return -1;
  }

  double distance(const Drone& a, const Drone& b) const {
    const double dx = std::abs(static_cast<double>(a.x - b.x)), dy = std::abs(static_cast<double>(a.y - b.y));
    switch (metric_) {
      case Metric::kChebyshev:
        return std::max(dx, dy);
      case Metric::kManhattan:
        return dx + dy;
      case Metric::kEuclidean:
        break;
    }
    return std::sqrt(dx * dx + dy * dy);
  }

  // Each flying drone sends its map, as it was before this exchange, to every flying drone within
  // comm_radius (one hop: no relaying in a step), and takes from each copy it receives every cell
  // it does not know. Maps travel as messages of one number per cell: 0 unknown, 1 explored, an
  // item's value plus 1; so a channel's zeros (nothing arrived yet, a copy lost with
  // comm_drop_fill=zeros) carry no knowledge, and a noised copy is read by rounding, an item's
  // value clamped into [item_value_min, item_value_max].
  void share_maps() {
    const int64_t cells = width_ * height_, k = slots();
    for (size_t j = 0; j < drones_.size(); ++j) {
      float* m = sent_.data() + j * cells;
      for (int64_t c = 0; c < cells; ++c) {
        const int32_t code = maps_[j][c];
        m[c] = code == kUnknown ? 0.0f : code == kExplored ? 1.0f : static_cast<float>(code) + 1.0f;
      }
    }
    for (size_t i = 0; i < drones_.size(); ++i) {
      int32_t* from = senders_.data() + i * k;
      std::fill(from, from + k, -1);
      if (!flying(i)) continue;
      int64_t slot = 0;
      for (size_t j = 0; j < drones_.size(); ++j) {
        if (j != i && flying(j) && distance(drones_[i], drones_[j]) <= radius_) from[slot++] = static_cast<int32_t>(j);
      }
    }
    channel_.transmit(sent_.data(), senders_.data(), static_cast<int>(k), received_.data(), received_mask_.data());
    for (size_t i = 0; i < drones_.size(); ++i) {
      for (int64_t slot = 0; slot < k; ++slot) {
        if (!received_mask_[i * k + slot]) continue;
        const float* copy = received_.data() + (i * k + slot) * cells;
        int32_t* map = maps_[i].data();
        for (int64_t c = 0; c < cells; ++c) {
          // Rounded half up: below 0.5 nothing, below 1.5 explored, else an item.
          const float v = copy[c];
          if (map[c] != kUnknown || !(v >= 0.5f)) continue;
          map[c] = v < 1.5f ? kExplored
                            : static_cast<int32_t>(std::clamp<double>(std::floor(static_cast<double>(v) + 0.5) - 1.0,
                                                                      static_cast<double>(value_min_),
                                                                      static_cast<double>(value_max_)));
        }
      }
    }
  }
  bool flying(size_t i) const { return drones_[i].active && !drones_[i].done && !ended_[i]; }

  // No human left on the board or aboard a drone.
  bool every_human_home() const {
    if (std::find(kind_.begin(), kind_.end(), Cell::kHuman) != kind_.end()) return false;
    return std::none_of(drones_.begin(), drones_.end(), [](const Drone& d) { return d.carrying; });
  }

  // Cells some drone has observed itself: what the team truly knows, whatever a noisy channel
  // made of the copies it exchanged (with a clean channel, the union of the drones' maps).
  int64_t team_observed() const { return observed_count_; }

  // Each observation element's scale for covey robustness: a map code's unit step (normalised:
  // the codes' range), the board's width and height for positions and offsets (normalised: 1), a
  // full battery (normalised: 1), 1 for carrying; 0 for a neighbour's in-range bit (structure).
  std::vector<float> obs_scale() const {
    const int64_t cells = width_ * height_;
    const float x = normalize_ ? 1.0f : static_cast<float>(width_), y = normalize_ ? 1.0f : static_cast<float>(height_);
    std::vector<float> s(static_cast<size_t>(obs_size()), 1.0f);
    s[cells] = x;
    s[cells + 1] = y;
    s[cells + 2] = normalize_ ? 1.0f : static_cast<float>(capacity_);
    for (int64_t k = 0; neighbours_ && k + 1 < agents_; ++k) {
      s[cells + 4 + 3 * k] = 0.0f;
      s[cells + 4 + 3 * k + 1] = x;
      s[cells + 4 + 3 * k + 2] = y;
    }
    return s;
  }

  int64_t slots() const { return std::max<int64_t>(1, agents_ - 1); }
  int64_t obs_size() const { return width_ * height_ + 4 + (neighbours_ ? 3 * (agents_ - 1) : 0); }

  // With observe_neighbours: entity 0 is the drone itself (its x, y, battery, carrying), entity
  // 1 + k the k-th other drone in index order (its dx, dy), shown while it is in radio range.
  static EntityLayout neighbour_entities(int64_t agents, int64_t cells) {
    EntityLayout layout(agents, {"x", "y", "battery", "carrying"}, {"self", "drone"},
                        "entity 0: the drone itself (x, y, battery, carrying); entity 1 + k: the k-th other drone in "
                        "index order (x, y: its offset dx, dy), masked while out of radio range");
    const auto c = static_cast<int32_t>(cells);
    layout.add(0, {c, c + 1, c + 2, c + 3});
    for (int32_t k = 0; k + 1 < agents; ++k) layout.add(1, {c + 4 + 3 * k + 1, c + 4 + 3 * k + 2, -1, -1});
    return layout;
  }

  float map_code(int32_t code) const {
    if (!normalize_) return static_cast<float>(code);
    if (code == kUnknown) return -1.0f;
    if (code == kExplored) return 0.0f;
    return static_cast<float>(code) / static_cast<float>(value_max_);
  }

  // Everything but rewards and flags, which are the step's to write. A drone whose flight ended in
  // the last step is shown as it ended; from the next step on its slot is inactive.
  void write_outputs(const OutputSlot& out) const {
    const GroupOutputs& g = out.groups[0];
    const int64_t cells = width_ * height_;
    const int64_t obs = obs_size();
    for (size_t i = 0; i < drones_.size(); ++i) {
      const Drone& d = drones_[i];
      g.active[i] = d.active ? 1 : 0;
      float* o = g.obs + static_cast<int64_t>(i) * obs;
      if (!d.active) {
        std::fill(o, o + obs, 0.0f);
        continue;
      }
      for (int64_t c = 0; c < cells; ++c) o[c] = map_code(maps_[i][c]);
      o[cells] = normalize_ ? static_cast<float>(d.x) / static_cast<float>(std::max<int64_t>(1, width_ - 1))
                            : static_cast<float>(d.x);
      o[cells + 1] = normalize_ ? static_cast<float>(d.y) / static_cast<float>(std::max<int64_t>(1, height_ - 1))
                                : static_cast<float>(d.y);
      o[cells + 2] = static_cast<float>(normalize_ ? d.battery / capacity_ : d.battery);
      o[cells + 3] = d.carrying ? 1.0f : 0.0f;
      if (!neighbours_) continue;
      // The other drones within radio range: [in range, dx, dy], dx and dy scaled like x and y.
      float* n = o + cells + 4;
      for (size_t j = 0, k = 0; j < drones_.size(); ++j) {
        if (j == i) continue;
        float* slot = n + 3 * k++;
        const Drone& e = drones_[j];
        const bool seen = e.active && distance(d, e) <= radius_;
        slot[0] = seen ? 1.0f : 0.0f;
        slot[1] = seen ? static_cast<float>(e.x - d.x) / (normalize_ ? static_cast<float>(std::max<int64_t>(1, width_ - 1)) : 1.0f) : 0.0f;
        slot[2] = seen ? static_cast<float>(e.y - d.y) / (normalize_ ? static_cast<float>(std::max<int64_t>(1, height_ - 1)) : 1.0f) : 0.0f;
      }
    }
    if (g.entities) {
      entities_.write_group(g, agents_, obs);
      const int64_t E = agents_, F = 4;
      for (int64_t i = 0; i < agents_; ++i) {
        if (!g.active[i]) continue;
        const float* n = g.obs + i * obs + cells + 4;
        for (int64_t k = 0; k + 1 < agents_; ++k) {
          if (n[3 * k] == 0.0f) entities_.hide(g.entities + i * E * F, g.entity_mask + i * E, g.entity_kind + i * E, 1 + k);
        }
      }
    }
    float* s = out.state;
    for (int64_t c = 0; c < cells; ++c) {
      s[c] = kind_[c] == Cell::kFree ? static_cast<float>(kExplored) : static_cast<float>(value_[c]);
      s[cells + c] = static_cast<float>(static_cast<int>(kind_[c]));
    }
    double battery = 0;
    for (size_t i = 0; i < drones_.size(); ++i) {
      const Drone& d = drones_[i];
      float* a = s + 2 * cells + 5 * static_cast<int64_t>(i);
      a[0] = static_cast<float>(d.x);
      a[1] = static_cast<float>(d.y);
      a[2] = static_cast<float>(d.battery);
      a[3] = d.carrying ? 1.0f : 0.0f;
      a[4] = g.active[i] ? 1.0f : 0.0f;
      if (out.positions) {
        out.positions[2 * i] = static_cast<float>(d.x);
        out.positions[2 * i + 1] = static_cast<float>(d.y);
      }
      battery += d.battery;
    }
    const int64_t known = team_observed();
    out.metrics[kCellsExplored] = static_cast<double>(known);
    out.metrics[kSteps] = static_cast<double>(steps_);
    out.metrics[kHumansFound] = static_cast<double>(found_);
    out.metrics[kHumansDelivered] = static_cast<double>(delivered_);
    out.metrics[kConverged] = converged_ ? 1.0 : 0.0;
    out.metrics[kExplorationRate] = static_cast<double>(known) / static_cast<double>(cells);
    out.metrics[kBatteryLeft] = battery / static_cast<double>(drones_.size());
  }

  const int64_t width_, height_, agents_, objects_, humans_;
  const double capacity_, decay_;
  const int64_t range_;
  const double radius_;
  const bool share_, noop_, team_ends_, normalize_, requires_rescue_, neighbours_;
  const int64_t value_min_, value_max_, max_steps_;
  const double explore_reward_, invalid_penalty_, leave_penalty_, crash_penalty_, rescue_reward_, delivery_reward_,
      completion_reward_;
  comm::Channel channel_;  // the maps' channel: the comm_* channel parameters (covey/comm/channel.h)
  EntityLayout entities_;
  Explore explore_ = Explore::kAnyNew;
  Metric metric_ = Metric::kChebyshev;
  EnvSpec spec_;

  std::vector<Cell> kind_;       // the true board, cell x * height + y
  std::vector<int32_t> value_;   // an item's value, 0 on free cells
  std::vector<Drone> drones_;
  std::vector<std::vector<int32_t>> maps_;  // each drone's own map: -2 unknown, -1 explored, item values
  std::vector<uint8_t> observed_;           // 1 where some drone has observed the cell itself
  int64_t observed_count_ = 0;
  int64_t steps_ = 0, found_ = 0, delivered_ = 0;
  bool converged_ = false;
  // Per step, kept to avoid allocating: the maps as messages, who hears whom, what arrived.
  std::vector<float> sent_;             // [agents, cells]
  std::vector<int32_t> senders_;        // [agents, slots]
  std::vector<float> received_;         // [agents, slots, cells]
  std::vector<uint8_t> received_mask_;  // [agents, slots]
  std::vector<double> reward_;
  std::vector<uint8_t> ended_;
  std::vector<Target> target_;
  std::vector<Drone> before_;
};

const EnvRegistrar registered({
    {"rescue/grid", "UAV search and rescue on a grid: drones map an unknown board, share maps in radio range, carry people home",
     {ParamDef::integer("width", 10, 2, 100, "board cells along x (the study: 10)"),
      ParamDef::integer("height", 10, 2, 100, "board cells along y (the study: 10)"),
      ParamDef::integer("agents", 3, 1, 32, "drones (the study: 1, 2 or 3)"),
      ParamDef::integer("objects", 3, 0, 10000, "obstacles on the board (the study: 3)"),
      ParamDef::integer("humans", 3, 0, 10000, "humans to find and carry to the base (the study: 3)"),
      ParamDef::real("battery", 100.0, 1e-9, 1e9, "each drone's battery at reset (the study: 100)"),
      ParamDef::real("battery_decay", 0.5, 0.0, 1e9, "battery spent per step (the study: 0.5)"),
      ParamDef::integer("observation_range", 1, 0, 100, "the window a drone observes: (2r + 1)^2 cells (the study: 1)"),
      ParamDef::real("comm_radius", 5.0, 0.0, 1e9, "drones this close (comm_metric) share maps (the study: 5)"),
      ParamDef::choice("comm_metric", "chebyshev", {"chebyshev", "manhattan", "euclidean"},
                       "the grid distance comm_radius is measured in (the study names none)"),
      ParamDef::boolean("share_maps", true,
                        "drones in radio range merge their maps every step (the collaboration switch), through a "
                        "channel the comm_noise, comm_delay and comm_drop parameters describe"),
      ParamDef::boolean("observe_neighbours", false,
                        "each observation ends with [in range, dx, dy] for every other drone, in index order (zeros "
                        "out of radio range), and the group gets an entity set of the drone and the drones in range"),
      ParamDef::boolean("noop_action", false, "a seventh action, 6: do nothing"),
      ParamDef::boolean("team_ends", true,
                        "one drone's terminal event (leaving, crashing, an empty battery) ends the episode for the team; "
                        "false: only that drone stops"),
      ParamDef::boolean("normalize_obs", false, "map codes, position and battery scaled to about [-1, 1]"),
      ParamDef::boolean("completion_requires_rescue", false,
                        "completion (and its reward) also needs every human delivered"),
      ParamDef::integer("item_value_min", 1, 1, 1 << 30, "smallest random value of an object or a human"),
      ParamDef::integer("item_value_max", 99, 1, 1 << 30, "largest random value of an object or a human"),
      ParamDef::integer("max_steps", 200, 1, 1 << 30, "steps after which the episode is truncated (the battery's 200)"),
      ParamDef::choice("explore_reward_reading", "any_new", {"any_new", "per_cell", "visit"},
                       "what a rewarded move is: its window showed the drone a cell it did not know; explore_reward "
                       "for each such cell; or the target cell itself was unknown (the study's literal rule)"),
      ParamDef::real("explore_reward", 10.0, -1e9, 1e9, "reward of a move that explores (the study: +10)"),
      ParamDef::real("invalid_penalty", -10.0, -1e9, 1e9,
                     "reward of an invalid action: a move that explores nothing or is blocked, a rescue with no human "
                     "in the window or while carrying, return-to-base at the base (the study: -10)"),
      ParamDef::real("leave_penalty", -10.0, -1e9, 1e9, "reward of a move off the board, which ends the drone's flight"),
      ParamDef::real("crash_penalty", -10.0, -1e9, 1e9, "reward of each drone in a crash"),
      ParamDef::real("rescue_reward", 0.0, -1e9, 1e9, "reward of picking up a human (the study: none)"),
      ParamDef::real("delivery_reward", 0.0, -1e9, 1e9, "reward of carrying a human to the base (the study: none)"),
      ParamDef::real("completion_reward", 100.0, -1e9, 1e9, "reward to every drone when the board is mapped (the study: +100)")},
     [](const ParamValues& p) { return std::make_unique<GridRescue>(p); }},
});

}  // namespace
}  // namespace covey::rescue
