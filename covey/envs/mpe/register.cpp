#include "covey/envs/mpe/register.h"

#include "covey/envs/mpe/mpe_env.h"
#include "covey/envs/mpe/simple_spread.h"
#include "covey/envs/mpe/simple_tag.h"

namespace covey::mpe {

namespace {
template <class Scenario>
EnvEntry entry(const std::string& name, const std::string& summary) {
  std::vector<ParamDef> params = Scenario::params();
  for (auto& p : common_params()) params.push_back(std::move(p));
  return {name, summary, std::move(params),
          [name](const ParamValues& values) { return std::make_unique<MpeEnv<Scenario>>(name, values); }};
}
}  // namespace

void register_envs(std::vector<EnvEntry>& into) {
  into.push_back(entry<SimpleSpread>("mpe/simple_spread", "N agents cover N landmarks, penalised for collisions"));
  into.push_back(entry<SimpleTag>("mpe/simple_tag", "adversaries chase faster good agents among obstacles"));
}

}  // namespace covey::mpe
