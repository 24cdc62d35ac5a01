// Checkpoints under faults: files.json records each file's size and SHA-256, and a damaged file is
// found before anything reads it; a resume passes over a damaged newest checkpoint with a warning;
// a policy read names the damaged checkpoint and the newest intact one; a checkpoint write that
// fails part-way (a file size limit, as a full disk fails it) stops the run with a message naming
// the checkpoint and the last good one, leaves no partial directory, and --resume continues from
// the last good one exactly.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/core/sha256.h"
#include "covey/policy/policy.h"
#include "covey/train/checkpoint.h"
#include "tests/learn/learn_test_support.h"

namespace covey::testing {
namespace {

namespace fs = std::filesystem;

// MAPPO with 64-unit networks: learner.pt (networks and optimiser moments) is several times larger
// than any other file the run writes, so a file size limit between the two fails the checkpoint
// write alone.
const char* kFaultsRun = R"(
name = "faults"
seed = 3
algo = "mappo"
[env]
name = "mpe/simple_spread"
num_envs = 4
[algo_params]
rollout_steps = 25
epochs = 1
minibatches = 1
[model]
hidden = 64
[train]
total_env_steps = 2000
log_every = 500
eval_every = 0
checkpoint_every = 1000
final_eval_episodes = 5
torch_threads = 1
)";

std::string faults_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The metrics rows without the timing columns (wall_s, eval_wall_s, steps_per_s: columns 4 to 6).
std::string faults_rows(const std::string& run) {
  std::stringstream in(read_text(run + "/metrics.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int column = 1; std::getline(cells, cell, ','); ++column) {
      if (column < 4 || column > 6) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

void resume(const std::string& run, const std::vector<std::string>& overrides = {}) {
  train::TrainOptions options;
  options.run_dir = run;
  options.resume = true;
  train::train(train::load_resume_config(run, overrides), options);
}

// Files larger than `bytes` cannot be written while it lives: writes past the limit fail with
// EFBIG, as they fail with ENOSPC on a full disk (SIGXFSZ, which would kill the process, ignored).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST(CheckpointFaults, FilesJsonRecordsEverySizeAndDigest) {
  const std::string run = temp_dir("files_json");
  train_toml(kFaultsRun, {"train.total_env_steps=1000"}, run);
  const std::string checkpoint = train::list_checkpoints(run).back();
  const auto manifest = nlohmann::json::parse(read_text(checkpoint + "/files.json"));
  EXPECT_EQ(manifest["format"], 1);
  ASSERT_EQ(manifest["files"].size(), 3u) << manifest.dump();
  for (const char* name : train::kCheckpointFiles) {
    const std::string bytes = read_text(checkpoint + "/" + name);
    EXPECT_EQ(manifest["files"][name]["bytes"], bytes.size()) << name;
    EXPECT_EQ(manifest["files"][name]["sha256"], sha256_hex(bytes)) << name;
  }
  EXPECT_TRUE(train::verify_checkpoint(checkpoint));
  fs::remove_all(run);
}

TEST(CheckpointFaults, EachDamageIsFoundBeforeTheFileIsRead) {
  const std::string run = temp_dir("damage");
  train_toml(kFaultsRun, {"train.total_env_steps=1000"}, run);
  const std::string intact = train::list_checkpoints(run).back();
  const std::string copy = run + "/copy";
  const auto damaged = [&](const std::string& name, const std::function<void(const std::string&)>& damage) {
    fs::remove_all(copy);
    fs::copy(intact, copy);
    damage(copy + "/" + name);
    return faults_error([&] { train::verify_checkpoint(copy); });
  };
  for (const char* name : train::kCheckpointFiles) {
    const std::string file = copy + "/" + name;
    std::string e = damaged(name, [](const std::string& f) { fs::resize_file(f, fs::file_size(f) - 1); });
    EXPECT_TRUE(mentions(e, file + " is truncated")) << e;
    e = damaged(name, [](const std::string& f) {
      std::string bytes = read_text(f);
      bytes[bytes.size() / 2] ^= 1;
      std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
    });
    EXPECT_TRUE(mentions(e, file + " is corrupt: its SHA-256")) << e;
    e = damaged(name, [](const std::string& f) { fs::remove(f); });
    EXPECT_TRUE(mentions(e, file + " is missing")) << e;
    // The policy layer refuses it the same way, before LibTorch reads the archive.
    EXPECT_TRUE(mentions(faults_error([&] { policy::Policy::load(copy); }), file + " is missing"));
  }
  // files.json itself: cut short, of another format, or naming a digest that is not one.
  const auto rewritten = [&](const std::function<void(nlohmann::json&)>& edit) {
    return damaged("files.json", [&](const std::string& f) {
      auto j = nlohmann::json::parse(read_text(f));
      edit(j);
      std::ofstream(f, std::ios::trunc) << j.dump();
    });
  };
  std::string e = damaged("files.json", [](const std::string& f) { fs::resize_file(f, 10); });
  EXPECT_TRUE(mentions(e, copy + "/files.json is corrupt or truncated")) << e;
  // A number no double holds is the JSON parser's out_of_range, not its parse_error (fuzz_file_manifest found it).
  e = damaged("files.json", [](const std::string& f) { std::ofstream(f, std::ios::trunc) << "6e955"; });
  EXPECT_TRUE(mentions(e, copy + "/files.json is corrupt or truncated")) << e;
  e = damaged("state.json", [](const std::string& f) { std::ofstream(f, std::ios::trunc) << "[1e400]"; });
  EXPECT_TRUE(mentions(e, "state.json is")) << e;
  e = rewritten([](nlohmann::json& j) { j["format"] = 2; });
  EXPECT_TRUE(mentions(e, "files.json.format: 2 is not one this covey reads")) << e;
  e = rewritten([](nlohmann::json& j) { j["files"]["learner.pt"]["sha256"] = "../../etc"; });
  EXPECT_TRUE(mentions(e, "files.json.files.learner.pt.sha256: \"../../etc\" is not 64 lowercase hex digits")) << e;
  e = rewritten([](nlohmann::json& j) { j["files"].erase("state.json"); });
  EXPECT_TRUE(mentions(e, "state.json")) << e;
  e = rewritten([](nlohmann::json& j) { j["files"]["policy.json"]["bytes"] = -1; });
  EXPECT_TRUE(mentions(e, "files.json.files.policy.json.bytes: -1 is negative")) << e;
  // A checkpoint an earlier covey wrote (no files.json) is read unverified.
  fs::remove_all(copy);
  fs::copy(intact, copy);
  fs::remove(copy + "/files.json");
  EXPECT_FALSE(train::verify_checkpoint(copy));
  EXPECT_NO_THROW(policy::Policy::load(copy));
  fs::remove_all(run);
}

TEST(CheckpointFaults, AResumePassesOverADamagedNewestCheckpointAndAPolicyReadNamesIt) {
  const std::string whole = temp_dir("whole_run"), run = temp_dir("cut_run");
  train_toml(kFaultsRun, {}, whole);
  train_toml(kFaultsRun, {}, run);
  const auto checkpoints = train::list_checkpoints(run);
  ASSERT_EQ(checkpoints.size(), 2u);
  const std::string newest = checkpoints.back(), previous = checkpoints.front();
  fs::resize_file(newest + "/learner.pt", fs::file_size(newest + "/learner.pt") / 2);

  // covey eval on the run: the damaged checkpoint and the newest intact one, by name.
  const std::string e = faults_error([&] { policy::Policy::load(run); });
  EXPECT_TRUE(mentions(e, newest + "/learner.pt is truncated")) << e;
  EXPECT_TRUE(mentions(e, "the newest intact checkpoint of " + run + " is " + previous)) << e;

  // --resume: from the previous checkpoint, with a warning, to the uninterrupted run's rows.
  ::testing::internal::CaptureStderr();
  resume(run);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(mentions(warning, "warning: checkpoint file " + newest + "/learner.pt is truncated")) << warning;
  EXPECT_TRUE(mentions(warning, "resuming from " + previous)) << warning;
  EXPECT_EQ(faults_rows(run), faults_rows(whole));
  EXPECT_TRUE(train::verify_checkpoint(train::list_checkpoints(run).back()));

  // With every checkpoint damaged there is nothing to resume from: each is named.
  for (const auto& c : train::list_checkpoints(run)) fs::resize_file(c + "/state.json", 3);
  const std::string none = faults_error([&] { resume(run); });
  EXPECT_TRUE(mentions(none, "--resume " + run + ": no intact checkpoint")) << none;
  for (const auto& c : train::list_checkpoints(run)) EXPECT_TRUE(mentions(none, c + "/state.json is truncated")) << none;
  fs::remove_all(whole);
  fs::remove_all(run);
}

TEST(CheckpointFaults, AFailedCheckpointWriteStopsTheRunAndResumeContinuesFromTheLastGoodOne) {
  const std::string whole = temp_dir("whole_limit"), run = temp_dir("limited");
  train_toml(kFaultsRun, {}, whole);
  // The limit: above every file the run writes but learner.pt, below learner.pt.
  uintmax_t learner = 0, others = 0;
  for (const auto& entry : fs::recursive_directory_iterator(whole)) {
    if (!entry.is_regular_file()) continue;
    (entry.path().filename() == "learner.pt" ? learner : others) =
        std::max(entry.path().filename() == "learner.pt" ? learner : others, entry.file_size());
  }
  ASSERT_LT(2 * others, learner) << "the test needs learner.pt to be the largest file by far";
  const rlim_t limit = static_cast<rlim_t>((others + learner) / 2);

  train_toml(kFaultsRun, {"train.total_env_steps=1000"}, run);
  const std::string good = train::list_checkpoints(run).back();
  std::string message = "no error";
  {
    const FileSizeLimit full_disk(limit);
    try {
      resume(run, {"train.total_env_steps=2000"});
    } catch (const InputError& e) {
      message = std::string("an InputError: ") + e.what();
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  const std::string failed = train::checkpoints_dir(run) + "/" + train::checkpoint_name(2000);
  EXPECT_TRUE(mentions(message, "could not write checkpoint " + failed + ": ")) << message;
  EXPECT_TRUE(mentions(message, "the last good checkpoint is " + good + " (covey train --resume " + run)) << message;
  EXPECT_EQ(train::list_checkpoints(run), std::vector<std::string>{good});
  for (const auto& entry : fs::directory_iterator(train::checkpoints_dir(run))) {
    EXPECT_EQ(entry.path().string(), good) << "left behind: " << entry.path();
  }
  resume(run, {"train.total_env_steps=2000"});
  EXPECT_EQ(faults_rows(run), faults_rows(whole));
  ASSERT_EQ(train::list_checkpoints(run).size(), 2u);
  EXPECT_EQ(fs::path(train::list_checkpoints(run).back()).filename(), train::checkpoint_name(2000));
  fs::remove_all(whole);
  fs::remove_all(run);
}

}  // namespace
}  // namespace covey::testing
