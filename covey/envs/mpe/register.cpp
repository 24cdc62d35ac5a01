// The MPE family's entries in the env registry: one MpeEnv per scenario.
#include "covey/env/registry.h"
#include "covey/envs/mpe/mpe_env.h"
#include "covey/envs/mpe/simple_adversary.h"
#include "covey/envs/mpe/simple_crypto.h"
#include "covey/envs/mpe/simple_push.h"
#include "covey/envs/mpe/simple_reference.h"
#include "covey/envs/mpe/simple_speaker_listener.h"
#include "covey/envs/mpe/simple_spread.h"
#include "covey/envs/mpe/simple_tag.h"
#include "covey/envs/mpe/simple_world_comm.h"

namespace covey::mpe {

namespace {
template <class Scenario>
EnvEntry entry(const std::string& name, const std::string& summary) {
  std::vector<ParamDef> params = Scenario::params();
  for (auto& p : common_params()) params.push_back(std::move(p));
  return {name, summary, std::move(params),
          [name](const ParamValues& values) { return std::make_unique<MpeEnv<Scenario>>(name, values); }};
}

const EnvRegistrar registered({
    entry<SimpleSpread>("mpe/simple_spread", "N agents cover N landmarks, penalised for collisions"),
    entry<SimpleTag>("mpe/simple_tag", "adversaries chase faster good agents among obstacles"),
    entry<SimpleAdversary>("mpe/simple_adversary", "good agents reach a goal landmark an adversary must guess"),
    entry<SimplePush>("mpe/simple_push", "an adversary pushes a good agent away from its goal"),
    entry<SimpleSpeakerListener>("mpe/simple_speaker_listener",
                                 "a speaker names the goal landmark, a listener goes there"),
    entry<SimpleReference>("mpe/simple_reference", "two agents each guide the other to a landmark only they see"),
    entry<SimpleCrypto>("mpe/simple_crypto", "alice sends bob a keyed message that eve tries to read"),
    entry<SimpleWorldComm>("mpe/simple_world_comm",
                           "a speaking leader guides adversaries hunting good agents in forests"),
});

}  // namespace
}  // namespace covey::mpe
