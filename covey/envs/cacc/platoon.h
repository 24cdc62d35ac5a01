// The CACC platoon of deeprl_network (Chu et al., ICLR 2020; envs/cacc_env.py at 13b3cfc), term for
// term: n vehicles behind an external leader, each driven by an OVM car-following controller
// whose gains (alpha, beta) its agent picks every 0.1 s.
//
// State (double precision, as the reference's numpy float64): per vehicle i the headway h_i (m;
// h_0 is the gap to the external leader), velocity v_i (m/s) and realised acceleration u_i (m/s^2),
// plus the leader's velocity profile v0s[0..T] and the step count t. A step with actions a:
//   u_i  = alpha*(vh(h_i) - v_i) + beta*(v_lead - v_i), all on the pre-step state, where
//          vh(h) = 0 for h <= 5, v_max/2*(1 - cos(pi*(h-5)/(35-5))) for 5 < h < 35, v_max otherwise,
//          and v_lead = v_{i-1}, or v0s[t] for vehicle 0;
//   v_i' = clip(v_i + clip(u_i, -2.5, 2.5)*dt, 0, v_max);  u_i' = (v_i' - v_i)/dt (realised);
//   h_i' = h_i + 0.5*dt*(v_lead(t) + v_lead(t+1) - v_i - v_i')  (trapezoidal);
//   collision when min_i h_i' < 1: every vehicle's reward is -1000 from then on and the state
//   freezes; otherwise r_i = -(h_i'-20)^2 - (v_i'-15)^2 - 0.1*u_i'^2, plus, for training only,
//   -5*min(h_i'-10, 0)^2. Then t advances (also when frozen).
// Observation of vehicle i (`_get_veh_state`), on the current state with v_lead as above at the
// current t: ((v_i-15)/15, clip((v_lead-v_i)/5, -2, 2), clip((vh(h_i)-v_i)/5, -2, 2),
// (h_i + (v_lead-v_i)*dt - 20)/20, u_i/2.5).
// Every expression keeps the reference's order of operations, so results agree to the last bit
// wherever the C library's cos agrees with numpy's.
#pragma once

#include <cstdint>
#include <vector>

namespace covey::cacc {

// The reference's [ENV_CONFIG], identical in all its CACC configs.
inline constexpr double kDt = 0.1;              // control_interval_sec
inline constexpr int64_t kEpisodeSteps = 600;   // episode_length_sec 60 / dt
inline constexpr int64_t kDoneEvery = 60;       // batch_size: after a collision, done at t % 60 == 0
inline constexpr double kHeadwayMin = 1.0;      // headway_min: collision below it
inline constexpr double kHeadwayStop = 5.0;     // headway_st: OVM stop headway
inline constexpr double kHeadwayGo = 35.0;      // headway_go: OVM full-speed headway
inline constexpr double kSpeedMax = 30.0;       // speed_max
inline constexpr double kAccelMax = 2.5;        // accel_max (accel_min = -2.5)
inline constexpr double kRewardV = 1.0;         // reward_v (a)
inline constexpr double kRewardU = 0.1;         // reward_u (b)
inline constexpr double kCollisionPenalty = 1000.0;  // collision_penalty (G)
inline constexpr double kHeadwayTarget = 20.0;  // headway_target (h*)
inline constexpr double kSpeedTarget = 15.0;    // speed_target (v*)
inline constexpr double kCollisionWeight = 5.0;     // COLLISION_WT (training reward only)
inline constexpr double kCollisionHeadway = 10.0;   // COLLISION_HEADWAY
inline constexpr double kVelocityDiffScale = 5.0;   // VDIFF
inline constexpr int kNumActions = 4;
inline constexpr int kObsSize = 5;
// a_map: action k -> (alpha, beta).
inline constexpr double kActionAlpha[kNumActions] = {0.0, 0.5, 0.0, 0.5};
inline constexpr double kActionBeta[kNumActions] = {0.0, 0.0, 0.5, 0.5};

// The OVM's headway-based desired speed vh(h).
double ovm_speed(double headway);

struct Platoon {
  std::vector<double> headway, velocity, accel;  // [n]
  std::vector<double> leader_velocity;           // [kEpisodeSteps + 1]
  int64_t t = 0;
  bool collision = false;
  // ovm_speed(headway[i]), kept with the headways (the step and the observation both need it,
  // and the cosine is most of a step's cost).
  std::vector<double> desired_speed;

  // Recomputes desired_speed after the headways were set from outside.
  void refresh_desired_speed();

  int n() const { return static_cast<int>(headway.size()); }
  // The reference's `done`: after a collision at the next multiple of 60 steps, else at 600.
  bool done() const { return collision_done() || t >= kEpisodeSteps; }
  bool collision_done() const { return collision && t % kDoneEvery == 0; }
  double lead_velocity(int i) const { return i ? velocity[i - 1] : leader_velocity[t]; }
};

// The reference's two starts; `draw` is the one uniform [0, 1) number its reset draws.
//   catchup:  h = 20 except h_0 = 20*(1.5 + draw); v = 15; leader at 15 throughout.
//   slowdown: h = 20; v = 15*(1.5 + draw) for all; the leader slows linearly from that speed to
//             15 over its first 300 entries (numpy's linspace), then keeps 15.
enum class Scenario { kCatchup, kSlowdown };
Platoon initial_platoon(Scenario scenario, int n, double draw);

// Scratch space for step(), so stepping allocates nothing.
struct StepScratch {
  std::vector<double> next_velocity, next_accel;
};

// One step (see the header comment): writes each vehicle's evaluation reward into eval_reward[n]
// and its training reward (with the headway term) into train_reward[n].
void step(Platoon& p, const int32_t* actions, StepScratch& scratch, double* eval_reward, double* train_reward);

// Vehicle i's 5-tuple on the current state.
void observe(const Platoon& p, int i, double out[kObsSize]);

// np.sum of a float64 vector, bit for bit: numpy's pairwise summation (sequential below 8
// elements, eight interleaved partial sums up to 128, halves recursively beyond).
double numpy_sum(const double* x, int64_t n);

}  // namespace covey::cacc
