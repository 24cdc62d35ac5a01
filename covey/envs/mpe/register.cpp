#include "covey/envs/mpe/register.h"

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
}  // namespace

void register_envs(std::vector<EnvEntry>& into) {
  into.push_back(entry<SimpleSpread>("mpe/simple_spread", "N agents cover N landmarks, penalised for collisions"));
  into.push_back(entry<SimpleTag>("mpe/simple_tag", "adversaries chase faster good agents among obstacles"));
  into.push_back(entry<SimpleAdversary>("mpe/simple_adversary",
                                        "good agents reach a goal landmark an adversary must guess"));
  into.push_back(entry<SimplePush>("mpe/simple_push", "an adversary pushes a good agent away from its goal"));
  into.push_back(entry<SimpleSpeakerListener>("mpe/simple_speaker_listener",
                                              "a speaker names the goal landmark, a listener goes there"));
  into.push_back(entry<SimpleReference>("mpe/simple_reference",
                                        "two agents each guide the other to a landmark only they see"));
  into.push_back(entry<SimpleCrypto>("mpe/simple_crypto", "alice sends bob a keyed message that eve tries to read"));
  into.push_back(entry<SimpleWorldComm>("mpe/simple_world_comm",
                                        "a speaking leader guides adversaries hunting good agents in forests"));
}

}  // namespace covey::mpe
