// Golden updates: the behaviour of every registered algorithm, pinned. Each case trains a small
// seeded run through train(), the path `covey train` takes (config -> algorithm -> two calls of
// iterate()), and compares what the two updates produced with tests/data/golden/updates.json:
// every figure metrics.csv records for each update (the algorithm's statistics, the episodes'
// returns and metrics, the counters; not the timings) and a checksum of the learned networks
// after the second update (the sum and the sum of squares, in double, of every floating-point
// tensor under the checkpoint's "model/<group>" archives, and how many elements they hold).
//
// A change that keeps an algorithm's behaviour keeps these figures. A change that alters one on
// purpose regenerates only the cases it alters, and says so in its commit:
//   COVEY_WRITE_GOLDEN=1 build/covey_learn_tests --gtest_filter='Golden/GoldenUpdate.Matches/dial*'
// In that mode each case rewrites its own entry (the other entries are kept) and the file is
// replaced atomically, under a lock, so parallel test processes cannot lose an entry.
// A change that renames a config key or a statistic translates the cases' TOML, or the record's
// names, without touching a figure: the figures are what must not move.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <torch/csrc/jit/serialization/import.h>

#include "covey/algos/registry.h"
#include "covey/core/files.h"
#include "covey/train/checkpoint.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {
namespace golden {

struct Case {
  std::string name;
  std::string toml;  // everything but [train], which every case shares (train_section)
  int64_t env_steps_per_update;
};

// Two updates, one metrics.csv row each, no evaluations, one checkpoint at the end. One thread
// everywhere: the figures must not depend on how work is split.
std::string train_section(int64_t env_steps_per_update, const std::string& extra = "") {
  return "[train]\ntotal_env_steps = " + std::to_string(2 * env_steps_per_update) +
         "\nlog_every = 1\neval_every = 0\nfinal_eval_episodes = 0\ncheckpoint_every = 1000000000\n"
         "torch_threads = 1\n" + extra;
}

// On-policy cases: mpe/simple_spread (3 agents, 25-step episodes) on 2 envs for 13 steps per
// update, so the second update's rollout crosses an episode's end (truncation, auto-reset).
std::string spread(const std::string& algo, const std::string& extra = "") {
  return "seed = 3\nalgo = \"" + algo + "\"\n[env]\nname = \"mpe/simple_spread\"\nnum_envs = 2\nthreads = 1\n" +
         extra;
}
// PPO's cases pin LibTorch's autograd step; the *_kernels cases pin the hand-written one (the
// default where a group supports it, covey/algos/actor_critic_kernels.h); A2C's the same.
const char* kPpoSmall = "[algo_params]\nrollout_steps = 13\nepochs = 3\nminibatches = 2\nkernel_steps = false\n";
const char* kPpoSmallKernels = "[algo_params]\nrollout_steps = 13\nepochs = 3\nminibatches = 2\n";
const char* kA2cSmall = "[algo_params]\nrollout_steps = 13\nkernel_steps = false\n";
const char* kA2cSmallKernels = "[algo_params]\nrollout_steps = 13\n";
const char* kModelSmall = "[model]\nhidden = 16\n";

// Networked cases: cacc/catchup with 4 vehicles on a chain, 2 envs, 10 steps per update.
std::string platoon(const std::string& algo, const std::string& extra_env = "", const std::string& extra_algo = "") {
  return "seed = 5\nalgo = \"" + algo +
         "\"\n[env]\nname = \"cacc/catchup\"\nnum_envs = 2\nthreads = 1\n[env.params]\nn_vehicle = 4\n"
         "train_reward = true\ncomm_topology = \"chain\"\n" +
         extra_env + "[algo_params]\nrollout_steps = 10\n" + extra_algo + "[model]\nhidden = 8\nfc = 8\n";
}

std::vector<Case> cases() {
  const int64_t spread_steps = 13 * 2, platoon_steps = 10 * 2;
  return {
      {"ippo_spread", spread("ippo", std::string(kPpoSmall) + kModelSmall), spread_steps},
      {"mappo_spread", spread("mappo", std::string(kPpoSmall) + kModelSmall), spread_steps},
      {"ippo_spread_kernels", spread("ippo", std::string(kPpoSmallKernels) + kModelSmall), spread_steps},
      {"mappo_spread_kernels", spread("mappo", std::string(kPpoSmallKernels) + kModelSmall), spread_steps},
      // Box actions, one network per agent, running observation normalisation.
      {"mappo_spread_box",
       spread("mappo", std::string("[env.params]\ncontinuous_actions = true\n") + kPpoSmall +
                           "[model]\nhidden = 16\nshare_parameters = false\ninput_norm = true\n"),
       spread_steps},
      // GRU actor and critic, trained on chunks of 5 steps (they must divide the rollout).
      {"mappo_spread_recurrent",
       spread("mappo", "[algo_params]\nrollout_steps = 15\nepochs = 3\nminibatches = 2\nchunk_length = 5\n"
                       "[model]\nhidden = 16\nrecurrent = true\n"),
       15 * 2},
      {"ia2c_spread", spread("ia2c", std::string(kA2cSmall) + kModelSmall), spread_steps},
      {"maa2c_spread", spread("maa2c", std::string(kA2cSmall) + kModelSmall), spread_steps},
      {"ia2c_spread_kernels", spread("ia2c", std::string(kA2cSmallKernels) + kModelSmall), spread_steps},
      {"maa2c_spread_kernels", spread("maa2c", std::string(kA2cSmallKernels) + kModelSmall), spread_steps},
      // COMA: the counterfactual critic, its TD(lambda) targets through a truncation, the team's
      // next actions sampled after the rollout's last step.
      {"coma_spread", spread("coma", std::string("[algo_params]\nrollout_steps = 13\ntarget_update = 1\n") + kModelSmall),
       spread_steps},
      {"ia2c_spread_recurrent", spread("ia2c", std::string(kA2cSmall) + "[model]\nhidden = 16\nrecurrent = true\n"),
       spread_steps},
      // A learning group beside a fixed one, with the running return scale.
      {"ippo_tag_fixed_agent",
       "seed = 3\nalgo = \"ippo\"\n[env]\nname = \"mpe/simple_tag\"\nnum_envs = 2\nthreads = 1\n"
       "[algo_params]\nrollout_steps = 13\nepochs = 2\nreward_norm = \"scale\"\nkernel_steps = false\n[model]\nhidden = 16\n"
       "[groups.agent]\npolicy = \"random\"\n",
       spread_steps},
      // Two learning groups with different spaces, rewards as the env pays them.
      {"maa2c_speaker_listener",
       "seed = 3\nalgo = \"maa2c\"\n[env]\nname = \"mpe/simple_speaker_listener\"\nnum_envs = 2\nthreads = 1\n"
       "[algo_params]\nrollout_steps = 13\nreward_norm = \"none\"\nkernel_steps = false\n[model]\nhidden = 16\n",
       spread_steps},
      // Episodes that end terminated every 2 steps: no bootstrap after them.
      {"ippo_two_step", "seed = 3\nalgo = \"ippo\"\n[env]\nname = \"toy/two_step\"\nnum_envs = 2\nthreads = 1\n"
                        "[algo_params]\nrollout_steps = 7\nepochs = 2\nkernel_steps = false\n[model]\nhidden = 16\n",
       7 * 2},
      {"ippo_two_step_kernels",
       "seed = 3\nalgo = \"ippo\"\n[env]\nname = \"toy/two_step\"\nnum_envs = 2\nthreads = 1\n"
       "[algo_params]\nrollout_steps = 7\nepochs = 2\n[model]\nhidden = 16\n",
       7 * 2},
      {"net_ia2c", platoon("net_ia2c"), platoon_steps},
      {"net_ia2c_fp", platoon("net_ia2c_fp"), platoon_steps},
      {"consensusnet", platoon("consensusnet"), platoon_steps},
      {"neurcomm", platoon("neurcomm"), platoon_steps},
      {"commnet", platoon("commnet"), platoon_steps},
      {"dial", platoon("dial"), platoon_steps},
      // The learned messages cross a noisy channel whose draws the update replays.
      {"dial_laplace_channel", platoon("dial", "comm_noise = \"laplace\"\ncomm_noise_scale = 0.5\n"), platoon_steps},
      // The PPO departures: two epochs of the clipped ratio on GAE(0.95) advantages.
      {"net_ia2c_clipped", platoon("net_ia2c", "", "epochs = 2\nclip = 0.2\ngae_lambda = 0.95\n"),
       platoon_steps},
      // Standardised advantages: the issue moves the family onto the shared masked version on
      // purpose, so this case alone is expected to change then.
      {"net_ia2c_normalized_advantages", platoon("net_ia2c", "", "normalize_advantages = true\n"), platoon_steps},
      // Off-policy cases: one vector step per iteration, then the updates it owes from the replay.
      // n-step returns and Polyak target updates, on the truncating spread.
      {"iql_spread_nstep",
       spread("iql", "[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 2\nn_step = 3\n"
                     "target_update = 0.5\n[model]\nhidden = 16\n"),
       2},
      // Terminations every 2 steps, hard target copies after every update.
      {"vdn_two_step",
       "seed = 3\nalgo = \"vdn\"\n[env]\nname = \"toy/two_step\"\nnum_envs = 8\nthreads = 1\n[algo_params]\n"
       "batch_size = 16\nlearning_starts = 8\nupdates_per_step = 2\ntarget_update = 1\n[model]\nhidden = 16\n",
       8},
      // A GRU agent network on whole episodes (the truncating spread's 25 steps), 2 per batch.
      {"qmix_spread_recurrent",
       spread("qmix", "[algo_params]\nbatch_size = 50\nlearning_starts = 2\nupdates_per_step = 2\ntarget_update = 2\n"
                      "[model]\nhidden = 16\nrecurrent = true\n"),
       2},
      {"qmix_spread",
       spread("qmix", "[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 3\ntarget_update = 2\n"
                      "[model]\nhidden = 16\n"),
       2},
      // The rescue study's learner on its board: a shared DQN with the Bellman rate, epsilon
      // decayed geometrically per finished episode, discount 0.8, hard target copies.
      {"iql_rescue_bellman",
       "seed = 3\nalgo = \"iql\"\n[env]\nname = \"rescue/grid\"\nnum_envs = 2\nthreads = 1\n[env.params]\n"
       "width = 6\nheight = 6\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 2\n"
       "gamma = 0.8\nbellman_rate = 0.9\ntarget_update = 5\nepsilon_unit = \"episodes\"\n"
       "epsilon_schedule = \"exponential\"\nepsilon_anneal_steps = 10\nepsilon_finish = 0.01\n"
       "standardise_rewards = false\n[model]\nhidden = 16\nagent_id = false\n",
       2},
      // The MADDPG family: Box actions with Polyak targets; Discrete actions through
      // the Gumbel-softmax with twin critics, target smoothing and a delayed actor; two learning
      // groups with their own critics.
      {"maddpg_spread_box",
       spread("maddpg", "[env.params]\ncontinuous_actions = true\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\n"
                        "updates_per_step = 2\ntarget_update = 0.5\n[model]\nhidden = 16\n"),
       2},
      {"matd3_spread",
       spread("matd3", "[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 3\n[model]\nhidden = 16\n"),
       2},
      {"ddpg_tag_box",
       "seed = 3\nalgo = \"ddpg\"\n[env]\nname = \"mpe/simple_tag\"\nnum_envs = 2\nthreads = 1\n[env.params]\n"
       "continuous_actions = true\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 2\n"
       "[model]\nhidden = 16\n",
       2},
      // MASAC: squashed-Gaussian actors, twin soft critics, the temperature.
      {"masac_spread_box",
       spread("masac", "[env.params]\ncontinuous_actions = true\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\n"
                       "updates_per_step = 2\n[model]\nhidden = 16\n"),
       2},
      // MAD4PG: the categorical critic on projected 3-step targets, hard target copies.
      {"mad4pg_spread_box",
       spread("mad4pg", "[env.params]\ncontinuous_actions = true\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\n"
                        "updates_per_step = 2\nn_step = 3\ntarget_update = 2\natoms = 11\nv_min = -20.0\nv_max = 0.0\n"
                        "[model]\nhidden = 16\n"),
       2},
      // A mixed team: MADDPG pursuers whose critics see the DDPG prey's actions.
      {"maddpg_tag_mixed",
       "seed = 3\nalgo = \"maddpg\"\n[env]\nname = \"mpe/simple_tag\"\nnum_envs = 2\nthreads = 1\n[env.params]\n"
       "continuous_actions = true\n[algo_params]\nbatch_size = 16\nlearning_starts = 2\nupdates_per_step = 2\n"
       "[model]\nhidden = 16\n[groups.agent]\nalgo = \"ddpg\"\n[groups.agent.algo_params]\nactor_lr = 0.001\n",
       2},
  };
}

void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

// The case's `algo = "..."`.
std::string algo_of(const Case& c) {
  const std::string key = "algo = \"";
  const size_t at = c.toml.find(key) + key.size();
  return c.toml.substr(at, c.toml.find('"', at) - at);
}

// Built with filesystem::path: string + literal here trips GCC 12's array-bounds false positive.
std::string golden_path() { return (std::filesystem::path(COVEY_TEST_DATA_DIR) / "golden" / "updates.json").string(); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// metrics.csv as one object per row, leaving out the timings (they vary) and the empty cells
// (no evaluation ran; no episode ended in that update).
nlohmann::ordered_json update_rows(const std::string& csv_path) {
  std::stringstream in(read_text(csv_path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  const std::set<std::string> timings = {"wall_s", "eval_wall_s", "steps_per_s"};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (size_t c = 0; c < header.size() && c < cells.size(); ++c) {
      if (timings.count(header[c]) || cells[c].empty()) continue;
      row[header[c]] = std::strtod(cells[c].c_str(), nullptr);
    }
    rows.push_back(row);
  }
  return rows;
}

// The learned networks of a checkpoint: every floating-point parameter and buffer under its
// "model/<group>" archives (networks and their normalisers; not the optimisers or acting state,
// whose layout a refactor may change without changing what is learned).
nlohmann::ordered_json parameter_checksum(const std::string& checkpoint) {
  const torch::jit::Module root = torch::jit::load(checkpoint + "/learner.pt");
  double sum = 0, sum_squares = 0;
  int64_t elements = 0;
  auto add = [&](const torch::Tensor& t) {
    if (!t.is_floating_point()) return;
    const auto d = t.detach().to(torch::kDouble);
    sum += d.sum().item<double>();
    sum_squares += d.square().sum().item<double>();
    elements += d.numel();
  };
  for (const auto& child : root.named_children()) {
    if (child.name.rfind("model/", 0) != 0) continue;
    for (const auto& p : child.value.named_parameters(/*recurse=*/true)) add(p.value);
    for (const auto& b : child.value.named_buffers(/*recurse=*/true)) add(b.value);
  }
  return {{"elements", elements}, {"sum", sum}, {"sum_squares", sum_squares}};
}

nlohmann::ordered_json run_case(const Case& c, const std::string& extra_train = "") {
  const std::string dir = temp_dir("golden");
  const auto summary = train_toml(c.toml + train_section(c.env_steps_per_update, extra_train), {}, dir);
  EXPECT_EQ(summary.env_steps, 2 * c.env_steps_per_update);
  const auto checkpoints = train::list_checkpoints(dir);
  EXPECT_EQ(checkpoints.size(), 1u);
  nlohmann::ordered_json entry = {{"updates", update_rows(dir + "/metrics.csv")},
                                  {"parameters", parameter_checksum(checkpoints.back())}};
  std::filesystem::remove_all(dir);
  return entry;
}

// Rewrites the case's entry of the golden file, keeping the others; the directory's lock keeps
// two writing test processes from losing each other's entries.
void write_entry(const std::string& name, const nlohmann::ordered_json& entry) {
  const std::string path = golden_path();
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const int lock = ::open(std::filesystem::path(path).parent_path().c_str(), O_RDONLY);
  ASSERT_GE(lock, 0) << "cannot open the directory of " << path;
  ASSERT_EQ(::flock(lock, LOCK_EX), 0);
  nlohmann::ordered_json all = nlohmann::ordered_json::object();
  if (std::filesystem::exists(path)) all = nlohmann::ordered_json::parse(read_file(path));
  all[name] = entry;
  // Cases in a stable order, so a regenerated file differs from the old one only where figures do.
  nlohmann::ordered_json sorted = nlohmann::ordered_json::object();
  std::vector<std::string> names;
  for (const auto& [k, v] : all.items()) names.push_back(k);
  std::sort(names.begin(), names.end());
  for (const auto& n : names) sorted[n] = all[n];
  write_file_atomically(path, sorted.dump(2) + "\n");
  ::flock(lock, LOCK_UN);
  ::close(lock);
}

// Relative tolerance 1e-6: on one machine the figures are identical, run after run, but another
// CPU may pick other BLAS kernels that round differently (and two updates amplify that a little).
// Any behavioural change moves the figures far more. The absolute floor keeps figures that are
// 0 in exact arithmetic (a clip fraction, a tiny KL) from failing on rounding alone.
bool close(double golden, double now) {
  return std::abs(golden - now) <= 1e-6 * std::max(std::abs(golden), std::abs(now)) + 1e-12;
}

void expect_same_figures(const nlohmann::ordered_json& golden, const nlohmann::ordered_json& now,
                         const std::string& where) {
  for (const auto& [k, v] : golden.items()) {
    if (!now.contains(k)) {
      ADD_FAILURE() << where << "." << k << ": recorded " << v << ", no longer produced";
      continue;
    }
    const double g = v.get<double>(), n = now[k].get<double>();
    if (!close(g, n)) {
      ADD_FAILURE() << where << "." << k << ": golden " << std::setprecision(17) << g << ", now " << n
                    << " (relative difference " << std::abs(g - n) / std::max(std::abs(g), 1e-300) << ")";
    }
  }
  for (const auto& [k, v] : now.items()) {
    if (!golden.contains(k)) ADD_FAILURE() << where << "." << k << " = " << v << ": not in the golden record";
  }
}

bool writing() {
  const char* w = std::getenv("COVEY_WRITE_GOLDEN");
  return w && std::string(w) == "1";
}

void expect_record(const std::string& name, const nlohmann::ordered_json& now) {
  ASSERT_TRUE(std::filesystem::exists(golden_path())) << golden_path() << " is missing (COVEY_WRITE_GOLDEN=1 writes it)";
  const auto all = nlohmann::ordered_json::parse(read_file(golden_path()));
  ASSERT_TRUE(all.contains(name)) << name << " has no golden record (COVEY_WRITE_GOLDEN=1 writes it)";
  const auto& golden = all[name];
  ASSERT_EQ(golden["updates"].size(), now["updates"].size());
  for (size_t u = 0; u < now["updates"].size(); ++u) {
    expect_same_figures(golden["updates"][u], now["updates"][u], name + " update " + std::to_string(u + 1));
  }
  EXPECT_EQ(golden["parameters"]["elements"], now["parameters"]["elements"]) << name;
  expect_same_figures(golden["parameters"], now["parameters"], name + " parameters");
}

class GoldenUpdate : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenUpdate, Matches) {
  const Case& c = GetParam();
  const nlohmann::ordered_json now = run_case(c);
  ASSERT_EQ(now["updates"].size(), 2u) << "expected one metrics.csv row per update";
  ASSERT_GT(now["parameters"]["elements"].get<int64_t>(), 0) << "no model/<group> tensors in the checkpoint";
  if (writing()) {
    write_entry(c.name, now);
    return;
  }
  expect_record(c.name, now);
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenUpdate, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// train.learner_threads = 2 runs an update's independent networks (an actor and its critic) side by
// side on two threads: every case of a learner that does so gives its one-thread record.
std::vector<Case> side_by_side_cases() {
  const std::set<std::string> learners = {"ippo", "mappo", "ia2c", "maa2c", "coma"};
  std::vector<Case> picked;
  for (const auto& c : cases()) {
    if (learners.count(algo_of(c))) picked.push_back(c);
  }
  return picked;
}

class GoldenOnTwoLearnerThreads : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenOnTwoLearnerThreads, MatchesTheOneThreadRecord) {
  if (writing()) GTEST_SKIP() << "writing the golden records";
  const Case& c = GetParam();
  expect_record(c.name, run_case(c, "learner_threads = 2\n"));
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenOnTwoLearnerThreads, ::testing::ValuesIn(side_by_side_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The cases above cover every algorithm `algo = "..."` accepts: a new one gets its own golden case.
TEST(GoldenUpdates, EveryRegisteredAlgorithmHasACase) {
  std::set<std::string> covered;
  for (const auto& c : cases()) {
    covered.insert(algo_of(c));
  }
  for (const auto& entry : algos::algorithm_registry()) EXPECT_TRUE(covered.count(entry.name)) << entry.name;
}

// Every golden record belongs to a case (a renamed or removed case leaves no stale record behind).
TEST(GoldenUpdates, EveryRecordHasACase) {
  if (writing()) GTEST_SKIP() << "writing the golden records";
  ASSERT_TRUE(std::filesystem::exists(golden_path())) << golden_path() << " is missing";
  std::set<std::string> names;
  for (const auto& c : cases()) names.insert(c.name);
  const auto records = nlohmann::ordered_json::parse(read_file(golden_path()));
  for (const auto& [k, v] : records.items()) {
    EXPECT_TRUE(names.count(k)) << k << " in " << golden_path() << " has no case";
  }
}

}  // namespace golden
}  // namespace
}  // namespace covey::testing
