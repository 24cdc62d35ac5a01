#include "covey/train/progress.h"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "covey/train/metrics_log.h"

namespace covey::train {

namespace {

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

}  // namespace

Progress::Progress(std::ostream* out, bool terminal, std::vector<int> learning_groups)
    : out_(out),
      terminal_(terminal),
      learning_groups_(std::move(learning_groups)),
      recent_return_(std::nan("")),
      last_eval_return_(std::nan("")) {}

void Progress::resumed(int64_t env_steps, double train_seconds) {
  start_steps_ = static_cast<double>(env_steps);
  start_seconds_ = train_seconds;
}

void Progress::row(int64_t env_steps, double rate, const rl::EpisodeStats& episodes,
                   std::optional<double> eval_return) {
  if (episodes.episodes) {
    double team = 0;
    for (int g : learning_groups_) team += episodes.return_sum[g] / episodes.episodes;
    recent_return_ = team / static_cast<double>(learning_groups_.size());
  }
  if (eval_return) last_eval_return_ = *eval_return;
  if (!out_ || terminal_) return;
  *out_ << "steps " << env_steps << "  " << human_count(rate) << " steps/s  return " << metric_number(recent_return_);
  if (eval_return) *out_ << "  eval " << metric_number(last_eval_return_);
  *out_ << "\n";
  out_->flush();
}

void Progress::update(int64_t env_steps, int64_t total, const LoopState& state, bool force) {
  if (!out_ || !terminal_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_drawn_ < std::chrono::milliseconds(250)) return;
  last_drawn_ = now;
  const double steps = static_cast<double>(env_steps);
  const double seconds = state.train_seconds - start_seconds_;
  const double rate = seconds > 0 ? (steps - start_steps_) / seconds : 0;
  const double eta = rate > 0 ? (static_cast<double>(total) - steps) / rate : 0;
  *out_ << "\r\033[K" << human_count(steps) << "/" << human_count(static_cast<double>(total)) << " steps  "
        << human_count(rate) << " steps/s  return " << metric_number(recent_return_);
  if (state.evaluated) *out_ << "  eval " << metric_number(last_eval_return_);
  *out_ << "  ETA " << human_duration(eta) << std::flush;
}

void Progress::finish() {
  if (out_ && terminal_) *out_ << "\n";
}

void Progress::note(const std::string& line) {
  if (!out_) return;
  *out_ << (terminal_ ? "\r\033[K" : "") << line << "\n";
  out_->flush();
}

}  // namespace covey::train
