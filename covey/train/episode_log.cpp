#include "covey/train/episode_log.h"

#include <fstream>
#include <stdexcept>

#include "covey/core/error.h"
#include "covey/core/files.h"
#include "covey/train/metrics_log.h"

namespace covey::train {

EpisodeLog::EpisodeLog(std::string path, const EnvSpec& spec) : path_(std::move(path)), spec_(spec) {}

std::string EpisodeLog::header_line() const {
  std::string line = "episode,env_steps";
  for (const auto& g : spec_.groups) line += ",return/" + g.name;
  line += ",team_return_sum";
  for (const auto& m : spec_.metrics) line += "," + m.name;
  return line;
}

void EpisodeLog::create() const { write_file_atomically(path_, header_line() + "\n"); }

void EpisodeLog::cut_back(int64_t episodes) const {
  const std::string text = read_file(path_);
  size_t start = text.find('\n');
  if (start == std::string::npos || text.substr(0, start) != header_line()) {
    throw InputError("--resume: " + path_ + " does not have the columns this configuration writes");
  }
  ++start;
  for (int64_t kept = 0; kept < episodes; ++kept) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      throw InputError("--resume: " + path_ + " has " + std::to_string(kept) + " complete rows, the checkpoint counted " +
                       std::to_string(episodes) + " episodes");
    }
    start = end + 1;
  }
  write_file_atomically(path_, text.substr(0, start));
}

void EpisodeLog::append(const rl::EpisodeStats& episodes, int64_t first_index) const {
  if (episodes.episodes == 0) return;
  const int64_t size = rl::EpisodeStats::record_size(spec_);
  const size_t groups = spec_.groups.size();
  if (static_cast<int64_t>(episodes.records.size()) != episodes.episodes * size) {
    // Only a checkpoint written before episode records existed leaves its pending episodes unlisted.
    throw InputError("episodes.csv: " + std::to_string(episodes.episodes) + " episodes ended but " +
                     std::to_string(episodes.records.size() / size) +
                     " are recorded (a checkpoint older than train.episode_log cannot resume with it)");
  }
  std::string text;
  // Appended field by field: GCC 12 misreads chains of string operator+ here as an overflow.
  const auto field = [&](const std::string& value) {
    text.push_back(',');
    text.append(value);
  };
  for (int64_t e = 0; e < episodes.episodes; ++e) {
    const double* r = episodes.records.data() + e * size;
    text.append(std::to_string(first_index + e));
    field(std::to_string(static_cast<int64_t>(r[0])));
    double team = 0;
    for (size_t g = 0; g < groups; ++g) {
      field(metric_number(r[1 + g]));
      team += r[1 + g] * static_cast<double>(spec_.groups[g].num_agents());
    }
    field(metric_number(team));
    for (int64_t m = 0; m < spec_.num_metrics(); ++m) field(metric_number(r[1 + groups + m]));
    text.push_back('\n');
  }
  std::ofstream out(path_, std::ios::app);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot append to " + path_);
}

}  // namespace covey::train
