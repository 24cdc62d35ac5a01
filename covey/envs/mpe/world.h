// The MPE physics world, exactly as PettingZoo 1.25 / MPE2 define it (core.py).
//
// Entities are agents (first, in agent order) then landmarks; that order fixes the collision loop
// and the order in which forces add up. State is double precision, structure of arrays. One
// step(): action forces (u, already scaled by the agent's sensitivity), soft-contact forces over
// colliding pairs a < b, then per movable entity: position += old velocity * dt, velocity *= 1 -
// damping, velocity += force * dt (mass is 1 everywhere), speed clipped to max_speed; then
// communication state c = the action's c (zeros for silent agents).
//
// The contact force uses numpy's logaddexp with glibc's scalar exp/log1p: a vectorised exp
// changes last digits, which contacts amplify. A pair farther apart than kFarGap beyond touching
// is skipped: its force is below 1e-53 and cannot change a position or a float32 observation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace covey::mpe {

// World constants (core.py World.__init__).
inline constexpr double kDt = 0.1;
inline constexpr double kDamping = 0.25;
inline constexpr double kContactForce = 1e2;
inline constexpr double kContactMargin = 1e-3;
inline constexpr int kMoveActions = 5;          // no-op, left, right, down, up
inline constexpr double kDefaultSensitivity = 5.0;
// Gap beyond touching past which a contact force is negligible: exp(-0.12 / 1e-3) < 1e-52.
inline constexpr double kFarGap = 0.12;

struct World {
  // --- configuration, fixed after finalize() ---
  int num_agents = 0;
  int num_landmarks = 0;
  int dim_c = 0;
  std::vector<std::string> names;       // [entities], reference names with spaces as '_'
  std::vector<double> size;             // [entities]
  std::vector<uint8_t> movable;         // [entities]
  std::vector<uint8_t> collide;         // [entities]
  std::vector<double> max_speed;        // [entities], < 0 when unlimited
  std::vector<uint8_t> silent;          // [agents]
  std::vector<double> sensitivity;      // [agents]: accel, or 5 when accel is None

  // --- state ---
  std::vector<double> px, py, vx, vy;   // [entities]
  std::vector<double> c;                // [agents * dim_c]

  // --- the current action, set by set_*_action before step() ---
  std::vector<double> ux, uy;           // [agents], already multiplied by sensitivity
  std::vector<double> action_c;         // [agents * dim_c]

  int num_entities() const { return num_agents + num_landmarks; }

  // Declares entities (agents first). Defaults as core.py: size 0.05, collide, max_speed None,
  // agents movable and speaking, landmarks immovable.
  int add_agent(std::string name, double entity_size, bool collides, bool is_silent, bool is_movable = true,
                double accel = -1, double speed_limit = -1);
  int add_landmark(std::string name, double entity_size, bool collides);
  // Sizes the state arrays and builds the collision pair list. Call once after adding entities.
  void finalize();

  // The action-space size of an agent (simple_env.py): 5 if movable (1 discrete / 0 continuous
  // otherwise), times dim_c (discrete) or plus dim_c (continuous) if it speaks.
  int action_size(int agent, bool continuous) const;
  // Decode an agent's action into u and action_c exactly as simple_env._set_action does.
  void set_discrete_action(int agent, int32_t action);
  void set_box_action(int agent, const float* action);

  void step();

 private:
  struct Pair {
    int a, b;
    double dist_min;  // size_a + size_b
    double far2;      // (dist_min + kFarGap)^2: beyond this squared distance the pair is skipped
    bool move_a, move_b;
  };
  struct Mover {
    int index;
    double max_speed;  // < 0 when unlimited
  };
  std::vector<Pair> pairs_;
  std::vector<Mover> movers_;    // movable entities, in entity order
  struct Run {
    int begin, count;
  };
  std::vector<Run> silent_c_;    // runs of c belonging to consecutive silent agents
  std::vector<int> speakers_;    // agents that are not silent
  std::vector<double> fx_, fy_;  // [entities] scratch
};

// numpy's scalar logaddexp(0, y).
double logaddexp0(double y);

}  // namespace covey::mpe
