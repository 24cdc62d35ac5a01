// The exported policy file (covey/policy/policy_file.h): a team saved from its checkpoint loads
// back and plays exactly as the checkpoint does, for every kind of learned group (shared and
// per-agent networks, Discrete and Box, recurrent, value-based, the MADDPG family's actors,
// networked teams), without the trainer's state; a damaged, foreign or newer file is an InputError
// saying what is wrong.
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/eval/evaluate.h"
#include "covey/policy/checkpoint_files.h"
#include "covey/policy/policy.h"
#include "covey/policy/policy_file.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json six_episodes(const policy::Policy& p) {
  const EnvFactory factory(p.env_name(), p.env_params());
  eval::EvalOptions o;
  o.episodes = 6;
  o.num_envs = 3;
  o.seed = 11;
  return eval::eval_report(factory.spec(), eval::evaluate(factory, p.actors(), o), o);
}

std::string exported_run(const std::string& algo, const std::string& env, const std::string& extra = "") {
  return "algo = \"" + algo + "\"\n[env]\nname = \"" + env + "\"\nnum_envs = 4\n" + extra +
         "\n[train]\ntotal_env_steps = 400\neval_every = 0\nfinal_eval_episodes = 0\ntorch_threads = 1\n";
}

struct ExportCase {
  std::string label, toml;
  std::vector<std::string> overrides;
};

TEST(PolicyFile, AnExportedTeamPlaysAsItsCheckpointWithoutTheTrainersState) {
  const std::string replay = "[algo_params]\nbuffer_size = 2000\nbatch_size = 32\nlearning_starts = 64\n";
  const std::vector<ExportCase> cases = {
      {"mappo", exported_run("mappo", "mpe/simple_spread"), {}},
      {"ippo-box-per-agent", exported_run("ippo", "mpe/simple_spread", "[env.params]\ncontinuous_actions = true"),
       {"model.share_parameters=false", "model.input_norm=true"}},
      {"mappo-gru-two-groups", exported_run("mappo", "mpe/simple_speaker_listener"), {"model.recurrent=true", "algo_params.chunk_length=5"}},
      {"qmix", exported_run("qmix", "mpe/simple_spread", replay), {}},
      {"maddpg-box", exported_run("maddpg", "mpe/simple_spread", "[env.params]\ncontinuous_actions = true\n" + replay), {}},
      {"mappo-against-random", exported_run("mappo", "mpe/simple_tag", "[groups.agent]\npolicy = \"random\""), {}},
  };
  for (const auto& c : cases) {
    const std::string dir = temp_dir("policy_file_" + c.label);
    train_toml(c.toml, c.overrides, dir);
    const auto from_checkpoint = policy::Policy::load(dir);
    const std::string file = dir + "/team.covey";
    from_checkpoint.save(file);
    ASSERT_TRUE(policy::looks_like_policy_file(file)) << c.label;
    const auto from_file = policy::Policy::load(file);
    EXPECT_EQ(from_file.env_name(), from_checkpoint.env_name()) << c.label;
    EXPECT_EQ(from_file.env_params(), from_checkpoint.env_params()) << c.label;
    EXPECT_EQ(from_file.env_steps(), 400) << c.label;
    ASSERT_EQ(from_file.num_groups(), from_checkpoint.num_groups()) << c.label;
    EXPECT_EQ(six_episodes(from_file).dump(), six_episodes(from_checkpoint).dump()) << c.label;
    // No optimiser, replay or target network: the file is smaller than the checkpoint's archive
    // (an off-policy run's replay alone is most of that).
    const auto checkpoint = policy::resolve_policy_checkpoint(dir);
    EXPECT_LT(fs::file_size(file), fs::file_size(checkpoint + "/learner.pt")) << c.label;
    // Saved again from the file, the same networks and policy.json come out.
    from_file.save(dir + "/again.covey");
    EXPECT_EQ(policy::read_policy_file(dir + "/again.covey").networks, policy::read_policy_file(file).networks)
        << c.label;
    fs::remove_all(dir);
  }
}

TEST(PolicyFile, ANetworkedTeamKeepsItsGraphAndChannels) {
  const std::string toml = R"(
algo = "dial"
[env]
name = "cacc/catchup"
num_envs = 2
[env.params]
n_vehicle = 4
comm_topology = "chain"
comm_noise = "laplace"
comm_noise_scale = 0.5
[model]
hidden = 16
fc = 16
[algo_params]
rollout_steps = 20
[train]
total_env_steps = 200
eval_every = 0
final_eval_episodes = 0
torch_threads = 1
)";
  const std::string dir = temp_dir("policy_file_dial");
  train_toml(toml, {}, dir);
  const auto from_checkpoint = policy::Policy::load(dir);
  from_checkpoint.save(dir + "/team.covey");
  const auto from_file = policy::Policy::load(dir + "/team.covey");
  ASSERT_TRUE(from_file.networked(0));
  EXPECT_EQ(six_episodes(from_file).dump(), six_episodes(from_checkpoint).dump());
  fs::remove_all(dir);
}

// Policy::act is const and keeps no state between calls: threads acting at once on their own
// observations get what one thread gets (docs/deploy.md promises it), for a recurrent policy too,
// each thread with its own hidden state.
TEST(PolicyFile, ConcurrentActCallsOnDistinctStatesGiveTheSequentialAnswers) {
  for (const bool recurrent : {false, true}) {
    const std::string dir = temp_dir("policy_threads");
    std::vector<std::string> overrides;
    if (recurrent) overrides = {"model.recurrent=true", "algo_params.chunk_length=5"};
    train_toml(exported_run("mappo", "mpe/simple_spread"), overrides, dir);
    const auto p = policy::Policy::load(dir);
    constexpr int kThreads = 4, kSteps = 50;
    // Thread t's observations at step s (made beforehand: torch's generator is shared), one env
    // of 3 agents per call.
    std::vector<std::vector<torch::Tensor>> observations(kThreads);
    torch::manual_seed(1000);
    for (auto& o : observations) {
      for (int s = 0; s < kSteps; ++s) o.push_back(torch::randn({1, 3, 18}));
    }
    auto obs = [&](int t, int s) { return observations[t][s]; };
    auto play = [&](int t) {
      std::vector<int64_t> actions;
      torch::Tensor hidden = recurrent ? p.initial_hidden(0, 1) : torch::Tensor();
      for (int s = 0; s < kSteps; ++s) {
        const auto a = p.act(0, obs(t, s), {}, recurrent ? &hidden : nullptr).contiguous();
        actions.insert(actions.end(), a.data_ptr<int64_t>(), a.data_ptr<int64_t>() + a.numel());
      }
      return actions;
    };
    std::vector<std::vector<int64_t>> alone(kThreads), together(kThreads);
    for (int t = 0; t < kThreads; ++t) alone[t] = play(t);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { together[t] = play(t); });
    for (auto& th : threads) th.join();
    EXPECT_EQ(together, alone) << (recurrent ? "recurrent" : "feed-forward");
    fs::remove_all(dir);
  }
}

// The InputError message loading `file` gives, or "no error".
std::string policy_file_error(const std::string& file) {
  try {
    policy::Policy::load(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PolicyFile, ADamagedForeignOrNewerFileIsAnInputErrorSayingWhat) {
  const std::string dir = temp_dir("policy_file_bad");
  train_toml(exported_run("mappo", "mpe/simple_spread"), {}, dir);
  const std::string good = dir + "/team.covey";
  policy::Policy::load(dir).save(good);
  const std::string bytes = read_text(good);
  auto write = [&](const std::string& name, const std::string& content) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  };
  const size_t newline = bytes.find('\n');
  EXPECT_NE(policy_file_error(write("newer.covey", "covey-policy 2" + bytes.substr(newline))).find(
                "format version 2 was written by a newer covey; this one reads format version 1"),
            std::string::npos);
  EXPECT_NE(policy_file_error(write("word.covey", "covey-policy one" + bytes.substr(newline))).find("is not a number"),
            std::string::npos);
  EXPECT_NE(policy_file_error(write("truncated.covey", bytes.substr(0, bytes.size() - 100))).find("truncated"),
            std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() - 200] = static_cast<char>(flipped[bytes.size() - 200] ^ 0x20);
  EXPECT_NE(policy_file_error(write("flipped.covey", flipped)).find("corrupt: the payload's CRC-32"), std::string::npos);
  // A file that is not a policy file at all is read as a checkpoint path, which it is not.
  EXPECT_NE(policy_file_error(write("notes.txt", "hello")).find("notes.txt"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace covey::testing
