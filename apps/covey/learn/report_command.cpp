// `covey report RUN_DIR... [--out report.html] [--points N]`: one self-contained HTML page of the
// runs (it opens from disk and makes no network request: Debian's Chart.js is inlined).
//
// The runs are grouped by configuration (covey/train/run_set.h). Per configuration and for every
// group's return and every env metric, of the training episodes and of the greedy evaluations
// during training, the page draws the mean over the configuration's runs and its 95% Student-t
// band against env-steps and against training seconds: each run's curve interpolated onto a
// common grid of N points (covey/eval/curves.h). Below the charts: the final evaluation of every
// run that has one (eval.json) summarised per configuration, the return's definition, each
// configuration's resolved keys and what sets it apart, and each run's throughput. Runs with a
// robustness.json (covey robustness) add a chart of SR against the perturbation's size.
// docs/cli.md#covey-report says how to read it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "apps/covey/learn/learn_common.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/core/json_fields.h"
#include "covey/env/registry.h"
#include "covey/eval/curves.h"
#include "covey/eval/evaluate.h"
#include "covey/eval/statistics.h"
#include "covey/train/run_set.h"

namespace covey::cli {

namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::vector<std::string> runs;
  std::string out = "report.html";
  int points = 100;
  int episode_block = 25;
};

struct LoadedRun {
  train::RunRecord record;
  train::MetricsTable metrics;
  train::MetricsTable episodes;  // episodes.csv's means over blocks of episodes; no rows without it
  nlohmann::json eval;           // null without eval.json
  // robustness.json (covey robustness) read back: its perturbation, rule and SR per rho; the
  // chart reads runs that have one.
  struct Robustness {
    std::string on, rule;
    std::vector<double> rho, safe_rate, low, high;
  };
  std::optional<Robustness> robustness{};
};

// episodes.csv (train.episode_log) in consecutive blocks of `block` episodes: per whole block, the
// episodes counted by its end ("episode") and the mean of every other column.
train::MetricsTable episode_blocks(const std::string& path, int block) {
  const train::MetricsTable t = train::read_run_csv(path, "episode");
  train::MetricsTable out;
  out.columns = t.columns;
  for (size_t start = 0; start + static_cast<size_t>(block) <= t.rows.size(); start += static_cast<size_t>(block)) {
    std::vector<double> mean(t.columns.size(), 0.0);
    mean[0] = static_cast<double>(start + static_cast<size_t>(block));
    for (size_t c = 1; c < t.columns.size(); ++c) {
      for (size_t r = start; r < start + static_cast<size_t>(block); ++r) mean[c] += t.rows[r][c];
      mean[c] /= block;
    }
    out.rows.push_back(std::move(mean));
  }
  return out;
}

// A JSON number, or null for NaN (JSON has no NaN).
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(number_or_null(x));
  return out;
}

// The series a chart draws: a column of metrics.csv, titled.
struct Series {
  std::string column, title;
};

std::vector<Series> chart_series(const EnvSpec& spec) {
  std::vector<Series> out;
  for (const char* eval : {"", "eval_"}) {
    const std::string what = *eval ? " (greedy evaluation)" : " (training episodes)";
    for (const auto& g : spec.groups) out.push_back({std::string(eval) + "return/" + g.name, g.name + " return" + what});
    for (const auto& m : spec.metrics) out.push_back({std::string(eval) + m.name, m.name + what});
  }
  return out;
}

// The series of episodes.csv: every group's return, the team's summed return, every metric.
std::vector<Series> episode_series(const EnvSpec& spec) {
  std::vector<Series> out;
  for (const auto& g : spec.groups) out.push_back({"return/" + g.name, g.name + " return (training episodes)"});
  out.push_back({"team_return_sum", "team return, summed over agents (training episodes)"});
  for (const auto& m : spec.metrics) out.push_back({m.name, m.name + " (training episodes)"});
  return out;
}

// A run's robustness.json, validated field by field (InputError naming the file and the field).
LoadedRun::Robustness read_robustness(const std::string& file) {
  const nlohmann::json j = read_json_file(file);
  LoadedRun::Robustness r;
  try {
    r.on = json_string(json_field(j, "on", ""), "on");
    r.rule = json_string(json_field(json_field(j, "safety", ""), "rule", "safety"), "safety.rule");
    const auto& levels = json_array(json_field(j, "levels", ""), "levels");
    if (levels.empty()) throw InputError("levels is empty");
    for (size_t i = 0; i < levels.size(); ++i) {
      const std::string at = "levels[" + std::to_string(i) + "]";
      r.rho.push_back(json_number(json_field(levels[i], "rho", at), at + ".rho"));
      r.safe_rate.push_back(json_number(json_field(levels[i], "safe_rate", at), at + ".safe_rate"));
      const auto ci = json_numbers(json_field(levels[i], "safe_ci95", at), at + ".safe_ci95", 2);
      r.low.push_back(ci[0]);
      r.high.push_back(ci[1]);
    }
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  return r;
}

// SR against rho: per configuration, the mean over its runs measured the same way (the first
// run's perturbation, rule and rhos) with its 95% band over runs, or one run's Wilson interval.
nlohmann::json robustness_chart(const std::vector<train::ConfigGroup>& configs, const std::vector<LoadedRun>& runs) {
  nlohmann::json lines = nlohmann::json::array();
  std::string what;
  for (const auto& c : configs) {
    std::vector<const LoadedRun::Robustness*> same;
    for (size_t i : c.runs) {
      const auto& r = runs[i].robustness;
      if (!r) continue;
      if (same.empty() || (r->on == same[0]->on && r->rule == same[0]->rule && r->rho == same[0]->rho)) {
        same.push_back(&*r);
      }
    }
    if (same.empty()) continue;
    if (what.empty()) what = same[0]->on + " perturbed; safe by " + same[0]->rule;
    std::vector<std::vector<double>> curves;
    for (const auto* r : same) curves.push_back(r->safe_rate);
    eval::Band b = eval::band(curves);
    for (auto* bound : {&b.low, &b.high}) {
      for (double& v : *bound) v = std::clamp(v, 0.0, 1.0);  // a share: the band stays in [0, 1]
    }
    const bool one = same.size() == 1;
    lines.push_back({{"config", c.label}, {"runs", same.size()}, {"x", numbers(same[0]->rho)},
                     {"mean", numbers(b.mean)}, {"low", numbers(one ? same[0]->low : b.low)},
                     {"high", numbers(one ? same[0]->high : b.high)}});
  }
  if (lines.empty()) return nullptr;
  return {{"title", "safety robustness: share of safe episodes (" + what + ")"},
          {"x", "rho (perturbation size)"},
          {"lines", lines}};
}

// One chart: per configuration, the band of `column` against `x` ("env_steps" or "wall_s" of
// metrics.csv, or "episode" of the runs' episode blocks).
nlohmann::json chart(const Series& s, const std::string& x, const std::vector<train::ConfigGroup>& configs,
                     const std::vector<LoadedRun>& runs, int points, int episode_block) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& c : configs) {
    std::vector<std::vector<double>> xs, ys;
    for (size_t i : c.runs) {
      const auto& m = x == "episode" ? runs[i].episodes : runs[i].metrics;
      const int cx = m.column(x), cy = m.column(s.column);
      if (cx < 0 || cy < 0) continue;
      std::vector<double> px, py;
      for (const auto& row : m.rows) {
        if (std::isnan(row[static_cast<size_t>(cy)])) continue;
        px.push_back(row[static_cast<size_t>(cx)]);
        py.push_back(row[static_cast<size_t>(cy)]);
      }
      if (px.empty()) continue;
      xs.push_back(px);
      ys.push_back(py);
    }
    if (xs.empty()) continue;
    const auto grid = eval::common_grid(xs, points);
    std::vector<std::vector<double>> curves;
    for (size_t r = 0; r < xs.size(); ++r) curves.push_back(eval::interpolate(xs[r], ys[r], grid));
    const eval::Band b = eval::band(curves);
    lines.push_back({{"config", c.label}, {"runs", xs.size()}, {"x", numbers(grid)}, {"mean", numbers(b.mean)},
                     {"low", numbers(b.low)}, {"high", numbers(b.high)}});
  }
  if (lines.empty()) return nullptr;
  const std::string axis = x == "env_steps" ? "env-steps"
                           : x == "wall_s"  ? "training seconds"
                                            : "training episodes (means over blocks of " + std::to_string(episode_block) + ")";
  return {{"title", s.title}, {"x", axis}, {"lines", lines}};
}

// Per configuration: every group's final return and every metric, over its runs with eval.json.
nlohmann::json final_table(const std::vector<train::ConfigGroup>& configs, const std::vector<LoadedRun>& runs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& c : configs) {
    std::map<std::string, std::vector<double>> figures;
    std::vector<std::string> order;
    int64_t episodes = 0;
    int evaluated = 0;
    for (size_t i : c.runs) {
      const auto& e = runs[i].eval;
      if (e.is_null()) continue;
      ++evaluated;
      episodes = e.value("episodes", int64_t{0});
      auto add = [&](const std::string& name, double v) {
        if (!figures.count(name)) order.push_back(name);
        figures[name].push_back(v);
      };
      for (const auto& [g, v] : e.at("groups").items()) add(g + " return", v.at("return_mean").get<double>());
      if (e.contains("metrics")) {
        for (const auto& [m, v] : e.at("metrics").items()) add(m, v.at("mean").get<double>());
      }
    }
    for (const auto& name : order) {
      const eval::Summary s = eval::summarize(figures[name]);
      rows.push_back({{"config", c.label}, {"figure", name}, {"mean", s.mean}, {"ci95", {s.ci95_low, s.ci95_high}},
                      {"runs", s.count}, {"of", c.runs.size()}, {"episodes", episodes}});
    }
    if (evaluated == 0) {
      rows.push_back({{"config", c.label}, {"figure", "no run has a final evaluation yet"}, {"runs", 0},
                      {"of", c.runs.size()}});
    }
  }
  return rows;
}

nlohmann::json throughput(const std::vector<train::ConfigGroup>& configs, const std::vector<LoadedRun>& runs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& c : configs) {
    for (size_t i : c.runs) {
      const auto& m = runs[i].metrics;
      if (m.rows.empty()) continue;
      const auto& last = m.rows.back();
      const int wall = m.column("wall_s"), updates = m.column("updates");
      const double seconds = wall >= 0 ? last[static_cast<size_t>(wall)] : NAN;
      rows.push_back({{"config", c.label},
                      {"run", runs[i].record.dir},
                      {"seed", runs[i].record.config.seed},
                      {"env_steps", last[0]},
                      {"training_s", number_or_null(seconds)},
                      {"env_steps_per_s", number_or_null(last[0] / seconds)},
                      {"updates_per_s", number_or_null(updates >= 0 ? last[static_cast<size_t>(updates)] / seconds : NAN)}});
    }
  }
  return rows;
}

const char* kPageScript = R"JS(
const palette = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
const color = {};
REPORT.configs.forEach((c, i) => { color[c.label] = palette[i % palette.length]; });
function alpha(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${n >> 16}, ${(n >> 8) & 255}, ${n & 255}, ${a})`;
}
function points(xs, ys) { return xs.map((x, i) => ({x: x, y: ys[i]})).filter(p => p.y !== null); }
const legend = document.getElementById('legend');
REPORT.configs.forEach(c => {
  const item = document.createElement('span');
  item.className = 'key';
  item.innerHTML = '<span class="swatch"></span>';
  item.firstChild.style.background = color[c.label];
  item.appendChild(document.createTextNode(c.label + ' (' + c.runs.length + ' runs)'));
  legend.appendChild(item);
});
const charts = document.getElementById('charts');
REPORT.charts.forEach(ch => {
  const box = document.createElement('div');
  box.className = 'chart';
  const canvas = document.createElement('canvas');
  box.appendChild(canvas);
  charts.appendChild(box);
  const datasets = [];
  ch.lines.forEach(l => {
    const c = color[l.config];
    datasets.push({label: l.config + ' low', data: points(l.x, l.low), borderWidth: 0, pointRadius: 0, fill: false});
    datasets.push({label: l.config + ' band', data: points(l.x, l.high), borderWidth: 0, pointRadius: 0,
                   fill: '-1', backgroundColor: alpha(c, 0.2)});
    datasets.push({label: l.config + ' (' + l.runs + ' runs here)', data: points(l.x, l.mean), borderColor: c,
                   backgroundColor: c, borderWidth: 2, pointRadius: 0, fill: false});
  });
  new Chart(canvas, {
    type: 'line',
    data: {datasets: datasets},
    options: {
      animation: false, parsing: false, normalized: true,
      plugins: {title: {display: true, text: ch.title}, legend: {display: false}},
      scales: {x: {type: 'linear', title: {display: true, text: ch.x}}}
    }
  });
});
function cell(row, text) { const td = document.createElement('td'); td.textContent = text; row.appendChild(td); }
function fmt(v) { return v === null || v === undefined ? '' : Number(v).toPrecision(5); }
const fin = document.getElementById('final');
REPORT.final.forEach(r => {
  const tr = document.createElement('tr');
  cell(tr, r.config); cell(tr, r.figure); cell(tr, fmt(r.mean));
  cell(tr, r.ci95 ? '[' + fmt(r.ci95[0]) + ', ' + fmt(r.ci95[1]) + ']' : '');
  cell(tr, r.runs + ' of ' + r.of); cell(tr, r.episodes === undefined ? '' : r.episodes);
  fin.appendChild(tr);
});
const thr = document.getElementById('throughput');
REPORT.throughput.forEach(r => {
  const tr = document.createElement('tr');
  cell(tr, r.config); cell(tr, r.run); cell(tr, r.seed); cell(tr, r.env_steps);
  cell(tr, fmt(r.training_s)); cell(tr, fmt(r.env_steps_per_s)); cell(tr, fmt(r.updates_per_s));
  thr.appendChild(tr);
});
const cfg = document.getElementById('configs');
REPORT.configs.forEach(c => {
  const d = document.createElement('details');
  const s = document.createElement('summary');
  s.textContent = c.label + ' (' + c.runs.length + ' runs): ' + (c.differs.length ? c.differs.join('; ') : 'the only configuration');
  s.style.color = color[c.label];
  const pre = document.createElement('pre');
  pre.textContent = c.lines.join('\n') + '\n\nruns:\n' + c.runs.join('\n');
  d.appendChild(s); d.appendChild(pre); cfg.appendChild(d);
});
document.getElementById('definition').textContent = REPORT.return_definition;
document.getElementById('status').textContent = 'drawn';
)JS";

const char* kPageStyle = R"CSS(
body { font-family: sans-serif; margin: 1.5em; color: #222; }
#charts { display: grid; grid-template-columns: repeat(auto-fill, minmax(430px, 1fr)); gap: 1em; }
.chart { height: 260px; }
#legend { margin: 0.5em 0 1em; }
.key { margin-right: 1.5em; white-space: nowrap; }
.swatch { display: inline-block; width: 1.6em; height: 0.8em; margin-right: 0.4em; vertical-align: middle; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
)CSS";

std::string page(const nlohmann::json& report, const std::string& chartjs) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>covey report: "
       << report["env"].get<std::string>() << "</title>\n<style>" << kPageStyle << "</style>\n<script>" << chartjs
       << "</script>\n</head>\n<body>\n<h1>covey report: " << report["env"].get<std::string>() << "</h1>\n"
       << "<p>Each line is the mean over a configuration's runs, its band the 95% Student-t interval over them, "
          "every run's curve interpolated onto a common grid. <span id=\"status\" hidden></span></p>\n"
       << "<div id=\"legend\"></div>\n<div id=\"charts\"></div>\n<h2>Final evaluation</h2>\n<p id=\"definition\"></p>\n"
       << "<table><thead><tr><th>config</th><th>figure</th><th>mean over runs</th><th>95% CI</th><th>runs</th>"
          "<th>episodes per run</th></tr></thead><tbody id=\"final\"></tbody></table>\n"
       << "<h2>Configurations</h2>\n<div id=\"configs\"></div>\n<h2>Throughput</h2>\n"
       << "<table><thead><tr><th>config</th><th>run</th><th>seed</th><th>env-steps</th><th>training s</th>"
          "<th>env-steps/s</th><th>updates/s</th></tr></thead><tbody id=\"throughput\"></tbody></table>\n"
       << "<script>const REPORT = " << script_safe(report.dump()) << ";</script>\n<script>" << kPageScript
       << "</script>\n</body>\n</html>\n";
  return html.str();
}

void run(const ReportOptions& o) {
  if (o.runs.empty()) throw InputError("covey report needs at least one run directory");
  if (o.points < 2 || o.points > 10000) throw InputError("--points " + std::to_string(o.points) + " must be in [2, 10000]");
  if (o.episode_block < 1 || o.episode_block > 1000000) {
    throw InputError("--episode-block " + std::to_string(o.episode_block) + " must be in [1, 1000000]");
  }
  std::vector<LoadedRun> runs;
  std::vector<train::RunRecord> records;
  for (const auto& dir : o.runs) {
    LoadedRun r{train::read_run_record(dir), train::read_metrics_csv((fs::path(dir) / "metrics.csv").string()), {},
                nullptr};
    if (r.metrics.rows.empty()) throw InputError((fs::path(dir) / "metrics.csv").string() + ": no rows yet");
    if (const fs::path episodes = fs::path(dir) / "episodes.csv"; fs::exists(episodes)) {
      r.episodes = episode_blocks(episodes.string(), o.episode_block);
    }
    if (auto e = train::read_final_eval(dir)) r.eval = std::move(*e);
    if (const fs::path rob = fs::path(dir) / "robustness.json"; fs::exists(rob)) r.robustness = read_robustness(rob.string());
    records.push_back(r.record);
    runs.push_back(std::move(r));
  }
  train::require_one_env(records);
  const auto configs = train::group_by_config(records);
  const EnvSpec spec = EnvFactory(records[0].config.env_name, records[0].config.env_params).spec();

  nlohmann::json report;
  report["env"] = records[0].config.env_name;
  report["return_definition"] = std::string("Return: ") + eval::kReturnDefinition;
  report["configs"] = nlohmann::json::array();
  for (const auto& c : configs) {
    nlohmann::json dirs = nlohmann::json::array();
    for (size_t i : c.runs) dirs.push_back(records[i].dir + " (seed " + std::to_string(records[i].config.seed) + ")");
    report["configs"].push_back({{"label", c.label}, {"differs", c.differs}, {"lines", c.lines}, {"runs", dirs}});
  }
  report["charts"] = nlohmann::json::array();
  for (const char* x : {"env_steps", "wall_s"}) {
    for (const auto& s : chart_series(spec)) {
      auto ch = chart(s, x, configs, runs, o.points, o.episode_block);
      if (!ch.is_null()) report["charts"].push_back(std::move(ch));
    }
  }
  // Runs with episodes.csv (train.episode_log) draw against training episodes too.
  for (const auto& s : episode_series(spec)) {
    auto ch = chart(s, "episode", configs, runs, o.points, o.episode_block);
    if (!ch.is_null()) report["charts"].push_back(std::move(ch));
  }
  // Runs measured by covey robustness draw SR against the perturbation's size.
  if (auto ch = robustness_chart(configs, runs); !ch.is_null()) report["charts"].push_back(std::move(ch));
  report["final"] = final_table(configs, runs);
  report["throughput"] = throughput(configs, runs);
  write_file_atomically(o.out, page(report, chartjs_source("covey report")));
  std::printf("report: %s (%zu runs, %zu configurations, %zu charts)\n", o.out.c_str(), runs.size(), configs.size(),
              report["charts"].size());
}

}  // namespace

void add_report_command(CLI::App& app) {
  const auto [command, options] = add_command<ReportOptions>(
      app, "report", "one self-contained HTML page of runs: learning curves across seeds, final evaluations, configs",
      run);
  command->add_option("runs", options->runs, "run directories (each with config.toml and metrics.csv)")->required();
  command->add_option("--out", options->out, "the HTML file to write (atomically)")->capture_default_str();
  command->add_option("--points", options->points, "grid points per curve")->capture_default_str();
  command->add_option("--episode-block", options->episode_block,
                      "episodes per point of the curves against training episodes (runs with episodes.csv)")
      ->capture_default_str();
}

}  // namespace covey::cli
