// `covey render RUN_DIR|CHECKPOINT [--episodes N] [--seed S] [--episode-seeds LIST] [--param k=v ...]
// [--stochastic] [--out replay.html]`, or without a trained policy `covey render --env NAME
// [--param k=v ...] [--policy GROUP=POLICY ...] [--action K] [...]`: episodes replayed in one
// self-contained HTML page (it opens from disk and makes no network request: Debian's Chart.js and
// covey's drawings are inlined).
//
// The episodes are covey eval's with the same flags (covey/eval/replay.h): episode j of the page is
// episode j of `covey eval` with that --seed (or the j-th of --episode-seeds), so an episode behind
// an evaluation's figure can be watched. Without a target the groups act by fixed policies as in
// `covey eval --env` (random unless --policy names another), or with --action K every agent of
// every group (all Discrete) takes action K, as `covey rollout --action K` has them.
//
// The page: the world drawn by the env family's drawing (covey/envs/<family>/draw.js, or the
// generic one that prints each frame), play / pause / step / scrub / speed, every agent's action,
// reward and return so far at the frame shown, every group's per-agent rewards, the episode metrics
// and the family's own curves over time. docs/cli.md#covey-render says how to read it;
// docs/architecture.md#drawings how a family adds its drawing.
#include <cstdio>
#include <sstream>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/embedded_scripts.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/eval/replay.h"
#include "covey/policy/actor.h"

namespace covey::cli {

namespace {

// At most this many episodes on one page: each carries every frame.
constexpr int64_t kMaxEpisodes = 100;

struct RenderOptions {
  std::string target;
  int64_t episodes = 1;
  bool episodes_given = false;
  uint64_t seed = 0;
  std::string episode_seeds;
  std::vector<std::string> params;
  bool stochastic = false;
  std::string out = "replay.html";
  std::string env;
  std::vector<std::string> policies;
  int64_t action = -1;  // >= 0: every agent takes this action
};

// Every agent of every group takes action `action` (rollout's --action).
class ConstantAction final : public ScriptedPolicy {
 public:
  explicit ConstantAction(int32_t action) : action_(action), name_("action " + std::to_string(action)) {}
  const std::string& name() const override { return name_; }
  void act(VectorEnv& env, int group, std::span<FastRandom>) const override {
    const int64_t n = env.num_envs() * env.spec().groups[group].num_agents();
    std::fill(env.discrete_actions(group), env.discrete_actions(group) + n, action_);
  }

 private:
  int32_t action_;
  std::string name_;
};

std::vector<std::shared_ptr<policy::Actor>> constant_actors(const EnvSpec& spec, int64_t action) {
  require_constant_action(spec, action);
  const auto policy = std::make_shared<ConstantAction>(static_cast<int32_t>(action));
  std::vector<std::shared_ptr<policy::Actor>> actors;
  for (size_t g = 0; g < spec.groups.size(); ++g) actors.push_back(policy::scripted_actor(policy));
  return actors;
}

// "mpe/simple_spread" -> "mpe": the family whose drawing draws it.
std::string drawing_family(const std::string& env) { return env.substr(0, env.find('/')); }

const char* kReplayStyle = R"CSS(
body { font-family: sans-serif; margin: 1.5em; color: #222; }
#controls { margin: 0.8em 0; display: flex; gap: 0.6em; align-items: center; flex-wrap: wrap; }
#scrub { width: 22em; }
#view { display: flex; gap: 1.5em; align-items: flex-start; }
#world { border: 1px solid #ccc; }
#charts { display: grid; grid-template-columns: repeat(auto-fill, minmax(430px, 1fr)); gap: 1em; margin-top: 1em; }
.chart { height: 240px; }
table { border-collapse: collapse; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; font-size: 0.9em; }
.note { color: #555; font-size: 0.9em; }
)CSS";

std::string replay_page(const nlohmann::json& replay, const std::string& chartjs) {
  std::ostringstream html;
  const std::string env = replay["env"].get<std::string>();
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>covey replay: " << env
       << "</title>\n<style>" << kReplayStyle << "</style>\n<script>" << chartjs << "</script>\n</head>\n<body>\n"
       << "<h1>covey replay: " << env << "</h1>\n<p id=\"source\" class=\"note\"></p>\n"
       << "<details class=\"note\"><summary>env parameters</summary><p id=\"params\"></p></details>\n"
       << "<div id=\"controls\"><select id=\"episode\"></select><button id=\"back\">&#9664; step</button>"
          "<button id=\"play\">play</button><button id=\"next\">step &#9654;</button>"
          "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\">"
          "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
          "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option><option value=\"4\">4x</option>"
          "<option value=\"10\">10x</option></select></label>"
          "<span>frame <span id=\"frame\">0</span> / <span id=\"last\">0</span></span>"
          "<span id=\"status\" hidden></span></div>\n"
       << "<p id=\"returns\"></p>\n<div id=\"view\"><canvas id=\"world\" width=\"600\" height=\"600\"></canvas>\n"
       << "<div><table><thead><tr><th>agent</th><th>group</th><th>action</th><th>reward</th><th>return so far</th>"
          "<th>active</th></tr></thead><tbody id=\"agents-body\"></tbody></table>\n"
          "<p id=\"metrics-now\" class=\"note\"></p>\n"
          "<p class=\"note\">Frame t is the world after step t (frame 0: the reset); the action and reward shown are "
          "step t's, the return the sum of the agent's rewards up to it.</p></div></div>\n"
       << "<div id=\"charts\"></div>\n"
       << "<script>const REPLAY = " << script_safe(replay.dump()) << ";\n"
       << "const DRAWINGS = {};\nfunction registerDrawing(family, drawing) { DRAWINGS[family] = drawing; }\n</script>\n";
  for (const auto& script : embedded_scripts()) html << "<script>" << script.text << "</script>\n";
  html << "</body>\n</html>\n";
  return html.str();
}

void run(const RenderOptions& o) {
  if (o.episodes < 1 || o.episodes > kMaxEpisodes) {
    throw InputError("--episodes " + std::to_string(o.episodes) + " must be in [1, " + std::to_string(kMaxEpisodes) +
                     "]: every frame of every episode goes into the page");
  }
  eval::EvalOptions options;
  set_episodes(options, o.episodes, o.episodes_given, o.episode_seeds);
  if (options.episodes > kMaxEpisodes) {
    throw InputError("--episode-seeds lists " + std::to_string(options.episodes) + " episodes, more than the " +
                     std::to_string(kMaxEpisodes) + " a page holds");
  }
  options.seed = o.seed;
  options.stochastic = o.stochastic;
  options.num_envs = options.episodes;
  options.threads = 1;
  const std::map<std::string, std::string> overrides = parse_params(o.params);
  if (o.target.empty() && o.env.empty()) {
    throw InputError("render: name a run or checkpoint directory, or --env NAME for an env without a trained policy");
  }
  if (!o.target.empty() && (!o.policies.empty() || o.action >= 0)) {
    throw InputError(std::string("render: ") + (o.action >= 0 ? "--action" : "--policy") +
                     " is for --env without a target; " + o.target + " acts by its trained policy");
  }
  if (o.action >= 0 && !o.policies.empty()) throw InputError("render: --action and --policy exclude each other");

  std::unique_ptr<EnvFactory> factory;
  std::vector<std::shared_ptr<policy::Actor>> actors;
  std::string source;
  if (!o.target.empty()) {
    const auto policy = policy::Policy::load(o.target);
    use_blas_kernels(policy.blas_kernels());
    if (!o.env.empty() && o.env != policy.env_name()) {
      throw InputError("render: " + o.target + " was trained on " + policy.env_name() + ", and --env names " + o.env +
                       ": a policy replays on the env it learned");
    }
    factory = std::make_unique<EnvFactory>(trained_env(policy, overrides, o.target));
    actors = policy.actors();
    source = "policy " + policy.checkpoint() + " (" + std::to_string(policy.env_steps()) + " env-steps)";
  } else {
    factory = std::make_unique<EnvFactory>(o.env, overrides);
    if (o.action >= 0) {
      actors = constant_actors(factory->spec(), o.action);
      source = "every agent takes action " + std::to_string(o.action);
    } else {
      actors = fixed_actors(factory->spec(), o.policies);
      const auto names = fixed_policy_names(factory->spec(), o.policies);
      source = "fixed policies: ";
      for (size_t g = 0; g < names.size(); ++g) source += (g ? "; " : "") + factory->spec().groups[g].name + " " + names[g];
    }
  }
  source += std::string(", ") + (o.stochastic ? "stochastic" : "greedy") + " actions, the episodes of covey eval --seed " +
            std::to_string(o.seed) + (o.episode_seeds.empty() ? "" : " --episode-seeds " + o.episode_seeds);

  const std::string chartjs = chartjs_source("covey render");
  eval::Replay replay = eval::record_replay(*factory, actors, options);
  nlohmann::json data = {{"env", factory->spec().name},
                         {"family", drawing_family(factory->spec().name)},
                         {"source", source},
                         {"params", factory->params().describe()},
                         {"agents", std::move(replay.agents)},
                         {"metric_names", std::move(replay.metric_names)},
                         {"episodes", std::move(replay.episodes)}};
  write_file_atomically(o.out, replay_page(data, chartjs));
  std::printf("replay: %s (%lld episodes of %s)\n", o.out.c_str(), static_cast<long long>(options.episodes),
              factory->spec().name.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  const auto [command, options] = add_command<RenderOptions>(
      app, "render", "replay episodes of a trained policy (or of fixed policies on --env) as a self-contained HTML page",
      run);
  command->add_option("target", options->target, "a run directory or checkpoint directory");
  command->add_option("--env", options->env,
                      "without a target: the env to replay with fixed policies (see --policy, --action)");
  command->add_option("--policy", options->policies,
                      "with --env: GROUP=POLICY, how a group acts (random, noop, scripted:<name>, checkpoint:<path>; "
                      "default random; repeatable)");
  command->add_option("--action", options->action, "with --env: every agent of every (Discrete) group takes action K")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--episodes", options->episodes, "episodes on the page")
      ->capture_default_str()
      ->each([given = &options->episodes_given](const std::string&) { *given = true; });
  add_param_option(command, options->params,
                   "env parameter, KEY=VALUE (repeatable); over a trained run's only those that keep its agents, "
                   "observations and actions, or another team size for a policy that reads any");
  command->add_option("--episode-seeds", options->episode_seeds,
                      "reset seeds of the episodes, FIRST:END:STEP (END exclusive) or a comma list, as covey eval");
  command->add_flag("--stochastic", options->stochastic, "sample actions instead of taking the greedy one");
  command->add_option("--seed", options->seed, "evaluation seed: episode j starts from (seed, j), as covey eval")
      ->check(non_negative_seed())
      ->capture_default_str();
  command->add_option("--out", options->out, "the HTML file to write (atomically)")->capture_default_str();
}

}  // namespace covey::cli
