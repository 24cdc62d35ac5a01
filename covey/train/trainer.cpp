#include "covey/train/trainer.h"

#include <dlfcn.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

#include <ATen/CPUGeneratorImpl.h>

#include "covey/algos/registry.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/json_fields.h"
#include "covey/eval/evaluate.h"
#include "covey/train/checkpoint.h"
#include "covey/rl/runner.h"

namespace fs = std::filesystem;

namespace covey::train {

void configure_threads(int64_t torch_threads) {
  // LibTorch frees a tensor's memory as soon as the tensor dies, and an update makes thousands of
  // megabyte-sized temporaries. With glibc's default thresholds each one is a fresh mmap (or heap
  // growth) whose pages fault in and are zeroed again: a third of the training time went to page
  // faults. Fixed thresholds keep freed memory in the heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  const int64_t n = torch_threads > 0 ? torch_threads : std::max(1u, std::thread::hardware_concurrency());
  torch::set_num_threads(static_cast<int>(n));
}

RunConfig load_resume_config(const std::string& run_dir, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    if (o.rfind("train.", 0) != 0) {
      throw InputError("--set " + o + ": a resumed run may change [train] keys only (train.<key>=value)");
    }
  }
  const std::string path = (fs::path(run_dir) / "config.toml").string();
  if (!fs::is_regular_file(path)) throw InputError("--resume " + run_dir + ": no config.toml (not a run directory)");
  return load_resolved_config(path, overrides);
}

namespace {

using Clock = std::chrono::steady_clock;

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &tm);
  return buffer;
}

std::string number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string human_count(double v) {
  char buffer[32];
  if (v >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.2fM", v / 1e6);
  } else if (v >= 1e3) {
    std::snprintf(buffer, sizeof buffer, "%.1fk", v / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  }
  return buffer;
}

std::string human_duration(double seconds) {
  char buffer[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lds", s);
  }
  return buffer;
}

// Everything of the loop that a checkpoint must carry besides the learner and the runner.
struct Counters {
  int64_t updates = 0;
  int64_t episodes = 0;
  int64_t next_log = 0, next_eval = 0, next_checkpoint = 0;
  double train_seconds = 0, eval_seconds = 0;
  int64_t interval_start_steps = 0;
  double interval_start_seconds = 0;
  std::map<std::string, double> stat_sums;
  int64_t stat_count = 0;
  bool evaluated = false;
  // select_policy = "best_validation": the best validation select_metric so far and its env-steps
  // (-1: none yet); checkpoints/best/ holds that policy.
  double best_score = 0;
  int64_t best_steps = -1;

  nlohmann::json to_json() const {
    return {{"best_score", best_score},
            {"best_steps", best_steps},
            {"updates", updates},
            {"episodes", episodes},
            {"next_log", next_log},
            {"next_eval", next_eval},
            {"next_checkpoint", next_checkpoint},
            {"train_seconds", train_seconds},
            {"eval_seconds", eval_seconds},
            {"interval_start_steps", interval_start_steps},
            {"interval_start_seconds", interval_start_seconds},
            {"stat_sums", stat_sums},
            {"stat_count", stat_count},
            {"evaluated", evaluated}};
  }
  void from_json(const nlohmann::json& j, const std::string& where) {
    auto integer = [&](const char* k) { return json_integer(json_field(j, k, where), where + "." + k); };
    auto real = [&](const char* k) { return json_number(json_field(j, k, where), where + "." + k); };
    updates = integer("updates");
    episodes = integer("episodes");
    next_log = integer("next_log");
    next_eval = integer("next_eval");
    next_checkpoint = integer("next_checkpoint");
    train_seconds = real("train_seconds");
    eval_seconds = real("eval_seconds");
    interval_start_steps = integer("interval_start_steps");
    interval_start_seconds = real("interval_start_seconds");
    stat_count = integer("stat_count");
    const auto& sums = json_field(j, "stat_sums", where);
    if (!sums.is_object()) throw InputError(where + ".stat_sums must be an object");
    stat_sums.clear();
    for (const auto& [k, v] : sums.items()) stat_sums[k] = json_number(v, where + ".stat_sums." + k);
    evaluated = json_bool(json_field(j, "evaluated", where), where + ".evaluated");
    // Checkpoints written before policy selection existed have neither key.
    best_steps = j.contains("best_steps") ? integer("best_steps") : -1;
    best_score = j.contains("best_score") ? real("best_score") : 0;
  }
};

class Training {
 public:
  Training(RunConfig config, const TrainOptions& options)
      : config_(std::move(config)),
        options_(options),
        factory_(config_.env_name, config_.env_params),
        eval_factory_(config_.env_name, config_.resolved_eval_env_params()),
        spec_(factory_.spec()),
        device_(parse_device(config_.device)) {
    configure_threads(config_.train.get_int("torch_threads"));
    torch::manual_seed(config_.seed);
    std::vector<rl::GroupControl> control;
    algos::LearnerSetup setup;
    setup.spec = spec_;
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      const std::string& policy = config_.group_policy.at(spec_.groups[g].name);
      rl::GroupControl c;
      c.learns = policy == "learn";
      if (!c.learns) c.scripted = make_scripted_policy(policy);
      control.push_back(c);
      if (c.learns) setup.learning_groups.push_back(static_cast<int>(g));
    }
    setup.model = config_.model;
    setup.params = config_.algo_params;
    setup.device = device_;
    setup.num_envs = config_.env.get_int("num_envs");
    learning_groups_ = setup.learning_groups;
    select_best_ = config_.train.get_choice("select_policy") == "best_validation";
    algos::TrainingSetup training;
    training.factory = &factory_;
    training.learner = setup;
    training.control = control;
    training.seed = config_.seed;
    training.threads = static_cast<int>(config_.env.get_int("threads"));
    algorithm_ = algos::find_algorithm(config_.algo).make(training);
    columns();
  }

  TrainSummary run() {
    prepare_run_dir();
    const auto& t = config_.train;
    const int64_t total = t.get_int("total_env_steps");
    const double stop_at = t.get_double("stop_at_return");
    std::string stop_reason = "budget";
    if (!options_.resume) {
      counters_.next_log = t.get_int("log_every");
      counters_.next_eval = t.get_int("eval_every") > 0 ? t.get_int("eval_every") : -1;
      counters_.next_checkpoint = t.get_int("checkpoint_every");
    }
    while (algorithm_->env_steps() < total) {
      const auto start = Clock::now();
      auto stats = algorithm_->iterate();
      ++counters_.updates;
      counters_.train_seconds += std::chrono::duration<double>(Clock::now() - start).count();
      check_finite(stats);
      for (const auto& [k, v] : stats) counters_.stat_sums[k] += v;
      ++counters_.stat_count;
      const int64_t steps = algorithm_->env_steps();

      std::vector<double> eval_returns;
      nlohmann::ordered_json eval_json;
      bool evaluated_now = false;
      // With policy selection the last policy is a candidate too.
      if (counters_.next_eval > 0 && (steps >= counters_.next_eval || (select_best_ && steps >= total))) {
        eval_json = evaluate(t.get_int("eval_episodes"), /*validation=*/true);
        evaluated_now = true;
        while (counters_.next_eval <= steps) counters_.next_eval += t.get_int("eval_every");
        const double team = team_return(eval_json);
        counters_.evaluated = true;
        if (!std::isnan(stop_at) && team >= stop_at) stop_reason = "stop_at_return";
        if (select_best_) {
          const double score = selection_score(eval_json);
          const bool better = config_.train.get_choice("select_goal") == "max" ? score > counters_.best_score
                                                                               : score < counters_.best_score;
          if (counters_.best_steps < 0 || better) {
            counters_.best_score = score;
            counters_.best_steps = steps;
            write_checkpoint_as(kBestCheckpointName);
          }
        }
      }
      const bool last = steps >= total || stop_reason != "budget";
      if (steps >= counters_.next_log || evaluated_now || last) {
        write_row(evaluated_now ? &eval_json : nullptr);
        while (counters_.next_log <= steps) counters_.next_log += t.get_int("log_every");
      }
      show_progress(total, last);
      if (steps >= counters_.next_checkpoint || last) {
        write_checkpoint();
        while (counters_.next_checkpoint <= steps) counters_.next_checkpoint += t.get_int("checkpoint_every");
      }
      if (stop_reason != "budget") break;
    }
    if (options_.progress && options_.progress_is_terminal) *options_.progress << "\n";

    TrainSummary summary;
    summary.run_dir = run_dir_;
    summary.env_steps = algorithm_->env_steps();
    summary.stop_reason = stop_reason;
    if (t.get_int("final_eval_episodes") > 0) {
      summary.final_eval = evaluate(t.get_int("final_eval_episodes"), /*validation=*/false);
      summary.final_eval["checkpoint"] = latest_checkpoint_;
      summary.final_eval["env_steps"] = algorithm_->env_steps();
      if (select_best_ && counters_.best_steps >= 0) {
        write_file_atomically((fs::path(run_dir_) / "eval_last.json").string(), summary.final_eval.dump(2) + "\n");
        summary.final_eval = evaluate_best(t.get_int("final_eval_episodes"));
      }
      write_file_atomically((fs::path(run_dir_) / "eval.json").string(), summary.final_eval.dump(2) + "\n");
    }
    summary.train_seconds = counters_.train_seconds;
    summary.eval_seconds = counters_.eval_seconds;
    return summary;
  }

 private:
  static torch::Device parse_device(const std::string& text) {
    try {
      torch::Device device(text);
      if (device.is_cuda() && !torch::cuda::is_available()) {
        throw InputError("device '" + text + "': CUDA is not available on this machine (use device = \"cpu\")");
      }
      return device;
    } catch (const c10::Error&) {
      throw InputError("device '" + text + "' is not a torch device (\"cpu\", \"cuda\", \"cuda:1\")");
    }
  }

  void columns() {
    header_ = {"env_steps", "updates", "episodes", "wall_s", "eval_wall_s", "steps_per_s"};
    for (const auto& g : spec_.groups) header_.push_back("return/" + g.name);
    for (const auto& m : spec_.metrics) header_.push_back(m.name);
    stat_names_ = algorithm_->stat_names();
    for (const auto& s : stat_names_) header_.push_back(s);
    for (const auto& g : spec_.groups) header_.push_back("eval_return/" + g.name);
    for (const auto& m : spec_.metrics) header_.push_back("eval_" + m.name);
  }

  std::string header_line() const {
    std::string line;
    for (const auto& h : header_) line += (line.empty() ? "" : ",") + h;
    return line;
  }

  void prepare_run_dir() {
    run_dir_ = options_.run_dir;
    if (options_.resume) {
      const std::string checkpoint = resolve_checkpoint(run_dir_);
      restore(checkpoint);
      cut_metrics((fs::path(run_dir_) / "metrics.csv").string());
      return;
    }
    if (run_dir_.empty()) {
      const std::string base = (fs::path(options_.runs_root) / (config_.name + "-" + utc_stamp())).string();
      run_dir_ = base;
      for (int n = 2; fs::exists(run_dir_); ++n) run_dir_ = base + "-" + std::to_string(n);
    } else if (fs::exists(fs::path(run_dir_) / "metrics.csv") || !list_checkpoints(run_dir_).empty()) {
      throw InputError("--run-dir " + run_dir_ + " already holds a run (use --resume " + run_dir_ +
                       " to continue it, or choose another directory)");
    }
    fs::create_directories(checkpoints_dir(run_dir_));
    write_file_atomically((fs::path(run_dir_) / "config.toml").string(), config_.to_toml());
    write_file_atomically((fs::path(run_dir_) / "metrics.csv").string(), header_line() + "\n");
  }

  // Keeps the header and the rows up to the restored step, dropping rows written after the
  // checkpoint (they will be written again, identically).
  void cut_metrics(const std::string& path) {
    const std::string text = read_file(path);
    std::vector<std::string> lines;
    size_t start = 0;
    // Only newline-terminated lines count: a last line without one was cut short by a crash.
    for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      lines.push_back(text.substr(start, end - start));
    }
    if (lines.empty() || lines[0] != header_line()) {
      throw InputError("--resume: " + path + " does not have the columns this configuration writes");
    }
    std::string kept = lines[0] + "\n";
    const int64_t steps = algorithm_->env_steps();
    for (size_t i = 1; i < lines.size(); ++i) {
      if (lines[i].empty()) continue;
      if (std::strtoll(lines[i].c_str(), nullptr, 10) > steps) break;
      kept += lines[i] + "\n";
    }
    write_file_atomically(path, kept);
  }

  void write_row(const nlohmann::ordered_json* eval_json) {
    const int64_t steps = algorithm_->env_steps();
    const rl::EpisodeStats episodes = algorithm_->take_episode_stats();
    counters_.episodes += episodes.episodes;
    const double interval_seconds = counters_.train_seconds - counters_.interval_start_seconds;
    const double rate = interval_seconds > 0 ? static_cast<double>(steps - counters_.interval_start_steps) / interval_seconds : 0;
    std::vector<std::string> row = {std::to_string(steps), std::to_string(counters_.updates),
                                    std::to_string(counters_.episodes), number(counters_.train_seconds),
                                    number(counters_.eval_seconds), number(rate)};
    for (size_t g = 0; g < spec_.groups.size(); ++g) {
      row.push_back(episodes.episodes ? number(episodes.return_sum[g] / episodes.episodes) : "");
    }
    for (size_t m = 0; m < spec_.metrics.size(); ++m) {
      row.push_back(episodes.episodes ? number(episodes.metric_sum[m] / episodes.episodes) : "");
    }
    for (const auto& s : stat_names_) {
      row.push_back(counters_.stat_count ? number(counters_.stat_sums[s] / counters_.stat_count) : "");
    }
    for (const auto& g : spec_.groups) {
      row.push_back(eval_json ? number((*eval_json)["groups"][g.name]["return_mean"].get<double>()) : "");
    }
    for (const auto& m : spec_.metrics) {
      row.push_back(eval_json ? number((*eval_json)["metrics"][m.name]["mean"].get<double>()) : "");
    }
    std::string line;
    for (const auto& v : row) line += (line.empty() ? "" : ",") + v;
    std::ofstream out((fs::path(run_dir_) / "metrics.csv").string(), std::ios::app);
    out << line << "\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot append to " + run_dir_ + "/metrics.csv");
    if (episodes.episodes) {
      double team = 0;
      for (int g : learning_groups_) team += episodes.return_sum[g] / episodes.episodes;
      recent_return_ = team / static_cast<double>(learning_groups_.size());
    }
    if (eval_json) last_eval_return_ = team_return(*eval_json);
    if (options_.progress && !options_.progress_is_terminal) {
      *options_.progress << "steps " << steps << "  " << human_count(rate) << " steps/s  return "
                         << number(recent_return_);
      if (eval_json) *options_.progress << "  eval " << number(last_eval_return_);
      *options_.progress << "\n";
      options_.progress->flush();
    }
    counters_.interval_start_steps = steps;
    counters_.interval_start_seconds = counters_.train_seconds;
    counters_.stat_sums.clear();
    counters_.stat_count = 0;
  }

  void show_progress(int64_t total, bool force) {
    if (!options_.progress || !options_.progress_is_terminal) return;
    const auto now = Clock::now();
    if (!force && now - last_progress_ < std::chrono::milliseconds(250)) return;
    last_progress_ = now;
    const double steps = static_cast<double>(algorithm_->env_steps());
    const double seconds = counters_.train_seconds - resume_seconds_;
    const double rate = seconds > 0 ? (steps - resumed_steps_) / seconds : 0;
    const double eta = rate > 0 ? (static_cast<double>(total) - steps) / rate : 0;
    *options_.progress << "\r\033[K" << human_count(steps) << "/" << human_count(static_cast<double>(total))
                       << " steps  " << human_count(rate) << " steps/s  return " << number(recent_return_);
    if (counters_.evaluated) *options_.progress << "  eval " << number(last_eval_return_);
    *options_.progress << "  ETA " << human_duration(eta) << std::flush;
  }

  // What policy selection compares: the team's return or one of the env's episode metrics.
  double selection_score(const nlohmann::ordered_json& eval_json) const {
    const std::string metric = config_.train.get_text("select_metric");
    if (metric == "return") return team_return(eval_json);
    return eval_json["metrics"][metric]["mean"].get<double>();
  }

  // The mean over learning groups of an evaluation's group returns.
  double team_return(const nlohmann::ordered_json& eval_json) const {
    double sum = 0;
    for (int g : learning_groups_) sum += eval_json["groups"][spec_.groups[g].name]["return_mean"].get<double>();
    return sum / static_cast<double>(learning_groups_.size());
  }

  // The learner's policy now, greedy; validation: on the validation seeds where the config has them.
  nlohmann::ordered_json evaluate(int64_t episodes, bool validation) {
    const auto start = Clock::now();
    const auto actors = algorithm_->actors();
    eval::EvalOptions o;
    o.episodes = episodes;
    const auto& t = config_.train;
    const bool held_out = validation && t.get_int("validation_seeds_from") >= 0;
    const int64_t from = t.get_int(held_out ? "validation_seeds_from" : "eval_seeds_from");
    const int64_t step = t.get_int(held_out ? "validation_seeds_step" : "eval_seeds_step");
    if (from >= 0) {
      for (int64_t j = 0; j < episodes; ++j) o.episode_seeds.push_back(static_cast<uint64_t>(from + j * step));
    }
    o.seed = static_cast<uint64_t>(config_.train.get_int("eval_seed"));
    o.num_envs = config_.train.get_int("eval_num_envs");
    o.threads = static_cast<int>(config_.env.get_int("threads"));
    auto report = eval::eval_report(spec_, eval::evaluate(eval_factory_, actors, o), o);
    counters_.eval_seconds += std::chrono::duration<double>(Clock::now() - start).count();
    return report;
  }

  // The final evaluation of checkpoints/best/, the policy the validation chose. Training is over:
  // the learner is overwritten with it (the last checkpoint already holds the last state).
  nlohmann::ordered_json evaluate_best(int64_t episodes) {
    const std::string best = best_checkpoint_dir(run_dir_);
    torch::serialize::InputArchive archive;
    read_archive((fs::path(best) / "learner.pt").string(), archive);
    algorithm_->load(archive);
    // Its own record of when it was chosen, in case a resumed run's counters predate it.
    const std::string state_file = (fs::path(best) / "state.json").string();
    Counters chosen;
    chosen.from_json(json_field(read_json(state_file), "counters", state_file), state_file + ".counters");
    auto report = evaluate(episodes, /*validation=*/false);
    report["checkpoint"] = best;
    report["env_steps"] = chosen.best_steps;
    report["selected_by"] = {{"select_policy", "best_validation"},
                             {"select_metric", config_.train.get_text("select_metric")},
                             {"select_goal", config_.train.get_choice("select_goal")},
                             {"validation_score", chosen.best_score},
                             {"validation_seeds_from", config_.train.get_int("validation_seeds_from")},
                             {"validation_seeds_step", config_.train.get_int("validation_seeds_step")},
                             {"validation_episodes", config_.train.get_int("eval_episodes")},
                             {"last_policy_eval", "eval_last.json"}};
    return report;
  }

  void check_finite(const std::map<std::string, double>& stats) {
    std::string bad;
    for (const auto& [k, v] : stats) {
      if (!std::isfinite(v)) {
        bad = k + " = " + number(v);
        break;
      }
    }
    if (bad.empty()) {
      const std::string parameter = algorithm_->non_finite_parameter();
      if (!parameter.empty()) bad = "parameter " + parameter;
    }
    if (bad.empty()) return;
    throw TrainingDiverged("training diverged at env step " + std::to_string(algorithm_->env_steps()) + ": " + bad +
                           " is not finite; last good checkpoint: " +
                           (latest_checkpoint_.empty() ? std::string("none") : latest_checkpoint_));
  }

  nlohmann::json manifest() {
    nlohmann::json groups = nlohmann::json::array();
    size_t learner = 0;
    for (const auto& g : spec_.groups) {
      nlohmann::json entry = {{"name", g.name}, {"policy", config_.group_policy.at(g.name)}};
      if (config_.group_policy.at(g.name) == "learn") entry["model"] = algorithm_->model_json(learner++);
      groups.push_back(entry);
    }
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [k, v] : config_.env_params) params[k] = v;
    return {{"format", 1}, {"env", config_.env_name}, {"env_params", params}, {"algo", config_.algo},
            {"env_steps", algorithm_->env_steps()}, {"groups", groups}};
  }

  void write_checkpoint() {
    latest_checkpoint_ = write_checkpoint_as(checkpoint_name(algorithm_->env_steps()));
    prune_checkpoints(run_dir_, config_.train.get_int("keep_checkpoints"));
  }

  // Writes the whole state as checkpoints/<name>/; returns its path.
  std::string write_checkpoint_as(const std::string& name) {
    const fs::path dir = checkpoints_dir(run_dir_);
    const fs::path partial = dir / ("." + name + ".partial");
    fs::remove_all(partial);
    fs::create_directories(partial);
    torch::serialize::OutputArchive archive;
    algorithm_->save(archive);
    {
      auto generator = at::detail::getDefaultCPUGenerator();
      std::lock_guard<std::mutex> lock(generator.mutex());
      archive.write("torch_rng", generator.get_state());
    }
    archive.save_to((partial / "learner.pt").string());
    nlohmann::json state = {{"format", 1}, {"env_steps", algorithm_->env_steps()}, {"counters", counters_.to_json()},
                            {"runner", algorithm_->save_state()}};
    write_file_atomically((partial / "state.json").string(), state.dump() + "\n");
    write_file_atomically((partial / "policy.json").string(), manifest().dump(2) + "\n");
    commit_checkpoint(partial.string(), (dir / name).string());
    return (dir / name).string();
  }

  void restore(const std::string& checkpoint) {
    torch::serialize::InputArchive archive;
    read_archive((fs::path(checkpoint) / "learner.pt").string(), archive);
    const std::string state_file = (fs::path(checkpoint) / "state.json").string();
    const nlohmann::json state = read_json(state_file);
    try {
      algorithm_->load(archive);
      torch::Tensor rng;
      archive.read("torch_rng", rng);
      auto generator = at::detail::getDefaultCPUGenerator();
      std::lock_guard<std::mutex> lock(generator.mutex());
      generator.set_state(rng);
    } catch (const c10::Error& e) {
      throw InputError("checkpoint " + checkpoint + "/learner.pt does not match this configuration: " +
                       e.what_without_backtrace());
    }
    if (!state.is_object()) throw InputError(state_file + ": must be a JSON object");
    counters_.from_json(json_field(state, "counters", state_file), state_file + ".counters");
    algorithm_->load_state(json_field(state, "runner", state_file));
    latest_checkpoint_ = checkpoint;
    resumed_steps_ = static_cast<double>(algorithm_->env_steps());
    resume_seconds_ = counters_.train_seconds;
  }

  RunConfig config_;
  TrainOptions options_;
  EnvFactory factory_, eval_factory_;
  EnvSpec spec_;
  torch::Device device_;
  std::unique_ptr<algos::TrainingAlgorithm> algorithm_;
  std::vector<int> learning_groups_;
  std::vector<std::string> header_, stat_names_;
  std::string run_dir_, latest_checkpoint_;
  Counters counters_;
  bool select_best_ = false;  // train.select_policy = "best_validation"
  double recent_return_ = std::nan(""), last_eval_return_ = std::nan("");
  double resumed_steps_ = 0, resume_seconds_ = 0;
  Clock::time_point last_progress_{};
};

}  // namespace

TrainSummary train(RunConfig config, const TrainOptions& options) {
  Training training(std::move(config), options);
  return training.run();
}

}  // namespace covey::train
