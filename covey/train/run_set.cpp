#include "covey/train/run_set.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "covey/core/error.h"
#include "covey/core/json_fields.h"

namespace covey::train {

namespace fs = std::filesystem;

RunRecord read_run_record(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": not a run directory");
  const std::string config_file = (fs::path(dir) / "config.toml").string();
  if (!fs::exists(config_file)) throw InputError(dir + ": no config.toml, so not a run directory");
  std::ostringstream ignored;  // an earlier covey's renamed keys do not matter to a reader
  return {dir, config::load_resolved_config(config_file, {}, &ignored)};
}

namespace {

// "section.key = value" lines of a resolved config, seed and name left out.
std::vector<std::string> config_lines(const config::RunConfig& c) {
  std::vector<std::string> lines;
  std::istringstream toml(c.to_toml());
  std::string line, section;
  while (std::getline(toml, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    if (section.empty() && (line.rfind("seed =", 0) == 0 || line.rfind("name =", 0) == 0)) continue;
    lines.push_back(section.empty() ? line : section + "." + line);
  }
  return lines;
}

}  // namespace

std::vector<ConfigGroup> group_by_config(const std::vector<RunRecord>& runs) {
  std::vector<ConfigGroup> groups;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto lines = config_lines(runs[i].config);
    size_t k = 0;
    while (k < groups.size() && groups[k].lines != lines) ++k;
    if (k == groups.size()) groups.push_back({runs[i].config.name, {}, lines, {}});
    groups[k].runs.push_back(i);
  }
  for (auto& g : groups) {
    for (const auto& line : g.lines) {
      const bool everywhere = std::all_of(groups.begin(), groups.end(), [&](const ConfigGroup& other) {
        return std::find(other.lines.begin(), other.lines.end(), line) != other.lines.end();
      });
      if (!everywhere) g.differs.push_back(line);
    }
  }
  std::map<std::string, int> seen;
  for (auto& g : groups) {
    const int n = ++seen[g.label];
    if (n > 1) g.label += " #" + std::to_string(n);
  }
  return groups;
}

void require_one_env(const std::vector<RunRecord>& runs) {
  for (const auto& r : runs) {
    if (r.config.env_name != runs[0].config.env_name) {
      throw InputError(r.dir + " trained " + r.config.env_name + " and " + runs[0].dir + " " + runs[0].config.env_name +
                       ": give runs of one env");
    }
  }
}

std::optional<nlohmann::json> read_final_eval(const std::string& dir) {
  const std::string file = (fs::path(dir) / "eval.json").string();
  if (!fs::exists(file)) return std::nullopt;
  nlohmann::json report = read_json_file(file);
  const auto& groups = json_field(report, "groups", file);
  if (!groups.is_object()) throw InputError(file + ".groups must be an object");
  for (const auto& [g, v] : groups.items()) {
    json_number(json_field(v, "return_mean", file + ".groups." + g), file + ".groups." + g + ".return_mean");
  }
  if (report.contains("metrics")) {
    if (!report["metrics"].is_object()) throw InputError(file + ".metrics must be an object");
    for (const auto& [m, v] : report["metrics"].items()) {
      json_number(json_field(v, "mean", file + ".metrics." + m), file + ".metrics." + m + ".mean");
    }
  }
  return report;
}

int MetricsTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

MetricsTable read_metrics_csv(const std::string& path) { return read_run_csv(path, "env_steps"); }

MetricsTable read_run_csv(const std::string& path, const std::string& first_column) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read it (a run directory holds it once it has logged)");
  MetricsTable t;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw InputError(path + ": empty, no header line");
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) t.columns.push_back(cell);
  if (t.column(first_column) != 0) throw InputError(path + ": its header does not start with " + first_column);
  for (int number = 2; std::getline(in, line); ++number) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      if (cell.empty()) {
        row.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cell.size()) {
        throw InputError(path + ":" + std::to_string(number) + ": '" + cell + "' in column " +
                         (row.size() < t.columns.size() ? t.columns[row.size()] : std::to_string(row.size() + 1)) +
                         " is not a number");
      }
      row.push_back(v);
    }
    if (!line.empty() && line.back() == ',') row.push_back(std::numeric_limits<double>::quiet_NaN());
    if (row.size() != t.columns.size()) {
      throw InputError(path + ":" + std::to_string(number) + ": " + std::to_string(row.size()) + " cells for " +
                       std::to_string(t.columns.size()) + " columns");
    }
    if (!t.rows.empty() && !(row[0] > t.rows.back()[0])) {
      throw InputError(path + ":" + std::to_string(number) + ": " + first_column + " does not increase");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace covey::train
