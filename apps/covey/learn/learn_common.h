// Shared by the learning commands: printing an evaluation report.
#pragma once

#include <nlohmann/json.hpp>

namespace covey::cli {

// One line per group ("agent: return -10.21 +- 0.12 (95% CI [-10.33, -10.09]) over 1000 episodes")
// and per metric.
void print_eval_summary(const nlohmann::ordered_json& report);

}  // namespace covey::cli
