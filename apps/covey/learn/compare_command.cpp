// `covey compare RUN_DIR... [--metric M] [--format md|csv|json] [--out FILE] [--resamples R]
// [--bootstrap-seed S]`: the final-performance table of finished runs, grouped by configuration
// (a configuration is the resolved config.toml less `seed` and `name`), with each configuration's
// mean and interquartile mean over its runs and the probability of improvement of each over each
// other, with 95% bootstrap intervals (covey/eval/comparison.h). docs/cli.md#covey-compare gives
// the statistics and the JSON schema.
//
// A run's figure is read from its eval.json: `return` (the default) is the mean over the run's
// learning groups of each group's return; `return/<group>` one group's return; any other name an
// episode metric's mean. The runs must be of one env; a run without eval.json, or without the
// metric, is an InputError naming the file.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/covey/cli_common.h"
#include "apps/covey/commands.h"
#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/eval/comparison.h"
#include "covey/train/run_set.h"

namespace covey::cli {

namespace {

struct CompareOptions {
  std::vector<std::string> runs;
  std::string metric = "return";
  std::string format = "md";
  std::string out;
  int64_t resamples = 2000;
  uint64_t seed = 0;
};

struct Config {
  std::string label;
  std::vector<size_t> runs;  // indices into the runs given
  std::vector<double> values;
  std::vector<std::string> differs;  // "section.key = value" where configurations disagree
  eval::Estimate mean, iqm;
};

// The figure `metric` of a run's final evaluation (read_final_eval() checked its numbers).
double run_figure(const std::string& dir, const config::RunConfig& config, const std::string& metric) {
  const std::string file = (std::filesystem::path(dir) / "eval.json").string();
  const auto report = train::read_final_eval(dir);
  if (!report) throw InputError(file + ": missing: the run has no final evaluation yet (covey eval " + dir + " writes one)");
  const nlohmann::json& groups = (*report)["groups"];
  auto group_return = [&](const std::string& g) { return groups.at(g).at("return_mean").get<double>(); };
  if (metric == "return") {
    double sum = 0;
    int n = 0;
    for (const auto& [group, policy] : config.group_policy) {
      if (policy != "learn") continue;
      if (!groups.contains(group)) throw InputError(file + ".groups: no group '" + group + "'");
      sum += group_return(group);
      ++n;
    }
    return sum / n;
  }
  if (metric.rfind("return/", 0) == 0) {
    const std::string group = metric.substr(7);
    if (!groups.contains(group)) {
      std::string names;
      for (const auto& [g, _] : groups.items()) names += (names.empty() ? "" : ", ") + g;
      throw InputError(file + ": no group '" + group + "' (its groups: " + names + ")");
    }
    return group_return(group);
  }
  const nlohmann::json metrics = report->value("metrics", nlohmann::json::object());
  if (!metrics.contains(metric)) {
    std::string names = "return, ";
    for (const auto& [g, _] : groups.items()) names += "return/" + g + ", ";
    for (const auto& [m, _] : metrics.items()) names += m + ", ";
    throw InputError(file + ": no metric '" + metric + "' (it has " + names.substr(0, names.size() - 2) + ")");
  }
  return metrics[metric].at("mean").get<double>();
}

std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}
std::string with_interval(const eval::Estimate& e) {
  return format_number(e.value) + " [" + format_number(e.ci95_low) + ", " + format_number(e.ci95_high) + "]";
}

nlohmann::ordered_json estimate_json(const eval::Estimate& e) {
  return {{"value", e.value}, {"ci95", {e.ci95_low, e.ci95_high}}};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char ch : s) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

void run(const CompareOptions& o) {
  if (o.runs.empty()) throw InputError("covey compare needs at least one run directory");
  if (o.resamples < 100) throw InputError("--resamples " + std::to_string(o.resamples) + " must be at least 100");
  if (o.format != "md" && o.format != "csv" && o.format != "json") {
    throw InputError("--format '" + o.format + "' must be md, csv or json");
  }
  std::vector<train::RunRecord> records;
  std::vector<double> values;  // each run's figure
  for (const auto& dir : o.runs) {
    records.push_back(train::read_run_record(dir));
    values.push_back(run_figure(dir, records.back().config, o.metric));
  }
  train::require_one_env(records);
  const std::string& env = records[0].config.env_name;
  std::vector<Config> configs;
  for (const auto& g : train::group_by_config(records)) {
    Config c;
    c.label = g.label;
    c.differs = g.differs;
    c.runs = g.runs;
    for (size_t i : g.runs) c.values.push_back(values[i]);
    configs.push_back(std::move(c));
  }
  const eval::BootstrapOptions boot{o.resamples, o.seed};
  std::vector<std::string> warnings;
  for (size_t k = 0; k < configs.size(); ++k) {
    auto& c = configs[k];
    c.mean = eval::bootstrap(c.values, eval::mean_of, boot, 2 * k);
    c.iqm = eval::bootstrap(c.values, eval::interquartile_mean, boot, 2 * k + 1);
    if (eval::few_seeds(static_cast<int64_t>(c.values.size()))) {
      warnings.push_back(c.label + " has " + std::to_string(c.values.size()) + " run(s): with fewer than " +
                         std::to_string(eval::kFewSeeds) +
                         " seeds the intervals and probabilities of improvement mean little");
    }
  }
  // P(row > column) for every ordered pair of configurations.
  std::vector<std::vector<eval::Estimate>> improvement(configs.size(), std::vector<eval::Estimate>(configs.size()));
  for (size_t a = 0; a < configs.size(); ++a) {
    for (size_t b = 0; b < configs.size(); ++b) {
      if (a == b) continue;
      improvement[a][b] = eval::bootstrap_improvement(configs[a].values, configs[b].values, boot,
                                                      1000000 + a * configs.size() + b);
    }
  }

  std::ostringstream out;
  if (o.format == "json") {
    nlohmann::ordered_json report;
    report["env"] = env;
    report["metric"] = o.metric;
    report["bootstrap"] = {{"resamples", o.resamples}, {"seed", o.seed}, {"interval", "percentile, 95%"}};
    report["warnings"] = warnings;
    report["configs"] = nlohmann::ordered_json::array();
    for (const auto& c : configs) {
      nlohmann::ordered_json entry;
      entry["label"] = c.label;
      entry["runs"] = nlohmann::ordered_json::array();
      for (size_t i : c.runs) {
        entry["runs"].push_back({{"dir", records[i].dir}, {"seed", records[i].config.seed}, {"value", values[i]}});
      }
      entry["mean"] = estimate_json(c.mean);
      entry["iqm"] = estimate_json(c.iqm);
      entry["differs"] = c.differs;
      report["configs"].push_back(entry);
    }
    report["probability_of_improvement"] = nlohmann::ordered_json::array();
    for (size_t a = 0; a < configs.size(); ++a) {
      for (size_t b = 0; b < configs.size(); ++b) {
        if (a == b) continue;
        nlohmann::ordered_json entry = {{"config", configs[a].label}, {"over", configs[b].label}};
        entry.update(estimate_json(improvement[a][b]));
        report["probability_of_improvement"].push_back(entry);
      }
    }
    out << report.dump(2) << "\n";
  } else if (o.format == "csv") {
    out.precision(10);  // as metrics.csv writes numbers
    out << "statistic,config,over,value,ci95_low,ci95_high,runs\n";
    for (size_t a = 0; a < configs.size(); ++a) {
      const auto& c = configs[a];
      for (const auto& [name, e] : {std::pair{"mean", c.mean}, {"iqm", c.iqm}}) {
        out << name << "," << csv_field(c.label) << ",," << e.value << "," << e.ci95_low << "," << e.ci95_high << ","
            << c.values.size() << "\n";
      }
      for (size_t b = 0; b < configs.size(); ++b) {
        if (a == b) continue;
        const auto& e = improvement[a][b];
        out << "probability_of_improvement," << csv_field(c.label) << "," << csv_field(configs[b].label) << "," << e.value
            << "," << e.ci95_low << "," << e.ci95_high << "," << c.values.size() << "\n";
      }
    }
  } else {
    out << "Final " << o.metric << " on " << env << ", per configuration over its runs (95% "
        << "percentile bootstrap intervals, " << o.resamples << " resamples, seed " << o.seed << "):\n\n";
    out << "| config | runs | mean | IQM | per run | differs |\n|---|---|---|---|---|---|\n";
    for (const auto& c : configs) {
      std::string values, differs;
      for (double v : c.values) values += (values.empty() ? "" : ", ") + format_number(v);
      for (const auto& d : c.differs) differs += (differs.empty() ? "" : "; ") + d;
      out << "| " << c.label << " | " << c.values.size() << " | " << with_interval(c.mean) << " | "
          << with_interval(c.iqm) << " | " << values << " | " << differs << " |\n";
    }
    if (configs.size() > 1) {
      out << "\nProbability of improvement, P(row > column) over pairs of runs:\n\n| |";
      for (const auto& c : configs) out << " " << c.label << " |";
      out << "\n|---|";
      for (size_t b = 0; b < configs.size(); ++b) out << "---|";
      out << "\n";
      for (size_t a = 0; a < configs.size(); ++a) {
        out << "| " << configs[a].label << " |";
        for (size_t b = 0; b < configs.size(); ++b) out << " " << (a == b ? std::string("") : with_interval(improvement[a][b])) << " |";
        out << "\n";
      }
    }
    if (!warnings.empty()) out << "\n";
    for (const auto& w : warnings) out << "warning: " << w << "\n";
  }
  // The Markdown table carries its warnings; on the terminal they are said once.
  if (!(o.format == "md" && o.out.empty())) {
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  if (o.out.empty()) {
    std::fputs(out.str().c_str(), stdout);
  } else {
    write_file_atomically(o.out, out.str());
    std::printf("saved %s\n", o.out.c_str());
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  const auto [command, options] = add_command<CompareOptions>(
      app, "compare", "the final-performance table of finished runs grouped by configuration, with bootstrap intervals",
      run);
  command->add_option("runs", options->runs, "run directories (each with config.toml and eval.json)")->required();
  command->add_option("--metric", options->metric,
                      "return (the mean over the learning groups), return/<group>, or an episode metric")
      ->capture_default_str();
  command->add_option("--format", options->format, "md, csv or json")->capture_default_str();
  command->add_option("--out", options->out, "write the table here (atomically) instead of to stdout");
  command->add_option("--resamples", options->resamples, "bootstrap resamples (at least 100)")->capture_default_str();
  command->add_option("--bootstrap-seed", options->seed, "the bootstrap's seed")->capture_default_str();
}

}  // namespace covey::cli
