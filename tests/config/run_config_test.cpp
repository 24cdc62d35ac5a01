// Run configs parse and validate without LibTorch: this program links no learning layer, so the
// only algorithm it knows is the schema it registers itself.
#include <gtest/gtest.h>

#include <string>

#include "covey/config/algorithm_schema.h"
#include "covey/config/run_config.h"
#include "covey/core/error.h"

namespace covey::config {
namespace {

const AlgorithmSchemaRegistrar kToy([] {
  AlgorithmSchema s;
  s.name = "toy_learner";
  s.summary = "a schema this test registers";
  s.params = {ParamDef::real("lr", 0.1, 0.0, 1.0, "step size")};
  s.model_params = {ParamDef::integer("hidden", 8, 1, 64, "units")};
  s.renamed = {{"algo_params.step_size", "algo_params.lr"}};
  return std::vector<AlgorithmSchema>{s};
});

const char* kToml = "algo = \"toy_learner\"\n[env]\nname = \"toy/two_step\"\n[algo_params]\nlr = 0.25\n";

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {},
                     ConfigOrigin origin = ConfigOrigin::kWritten) {
  try {
    parse_run_config(toml, "toy.toml", overrides, origin);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigWithoutTorch, ARegisteredSchemaIsTheOneAlgorithmKnown) {
  ASSERT_EQ(algorithm_schemas().size(), 1u);
  const RunConfig c = parse_run_config(kToml, "toy.toml", {"model.hidden=16"});
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("lr"), 0.25);
  EXPECT_EQ(c.model.get_int("hidden"), 16);
  // The resolved TOML reads back to the same values.
  const RunConfig again = parse_run_config(c.to_toml(), "resolved.toml");
  EXPECT_EQ(again.model.get_int("hidden"), 16);
}

TEST(ConfigWithoutTorch, KeysAndNamesTheSchemaDoesNotHaveAreInputErrors) {
  const std::string unread = error_of(kToml, {"algo_params.gamma=0.9"});
  EXPECT_NE(unread.find("algo_params.gamma"), std::string::npos) << unread;
  EXPECT_NE(unread.find("toy_learner"), std::string::npos) << unread;
  const std::string unknown = error_of(kToml, {"algo=toy_lerner"});
  EXPECT_NE(unknown.find("did you mean 'toy_learner'"), std::string::npos) << unknown;
  const std::string range = error_of(kToml, {"model.hidden=65"});
  EXPECT_NE(range.find("hidden"), std::string::npos) << range;
}

TEST(ConfigWithoutTorch, ARunDirectoryWrittenWithAnOldNameResumesWithItsValue) {
  const RunConfig c = parse_run_config(
      "algo = \"toy_learner\"\n[env]\nname = \"toy/two_step\"\n[algo_params]\nstep_size = 0.5\n", "config.toml", {},
      ConfigOrigin::kRunDirectory);
  EXPECT_DOUBLE_EQ(c.algo_params.get_double("lr"), 0.5);
  EXPECT_NE(c.warning.find("step_size"), std::string::npos) << c.warning;
}

}  // namespace
}  // namespace covey::config
