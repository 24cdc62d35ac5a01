// Every shipped config in configs/ is valid and named for what it trains.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "covey/config/run_config.h"

namespace covey::config {
namespace {

TEST(ShippedConfigs, EveryConfigParsesAndMatchesItsName) {
  const std::filesystem::path dir = std::filesystem::path(COVEY_TEST_DATA_DIR).parent_path().parent_path() / "configs";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const RunConfig c = load_run_config(entry.path().string());
    const std::string stem = entry.path().stem().string();
    EXPECT_EQ(c.name, stem);
    // <algo>_<env>, the env without its family (mappo_simple_spread), or with it where the env's
    // own name says little (iql_rescue_grid); with a set encoder, its name after the algorithm's
    // (mappo_are_simple_spread).
    const std::string family = c.env_name.substr(0, c.env_name.find('/'));
    const std::string task = c.env_name.substr(c.env_name.find('/') + 1);
    const auto& defs = c.model.defs();
    const bool has_encoder =
        std::any_of(defs.begin(), defs.end(), [](const ParamDef& d) { return d.name == "encoder"; });
    const std::string encoder = has_encoder ? c.model.get_choice("encoder") : "none";
    const std::string algo = encoder == "none" ? c.algo : c.algo + "_" + encoder;
    EXPECT_TRUE(stem == algo + "_" + task || stem == algo + "_" + family + "_" + task) << stem;
    ++count;
  }
  EXPECT_GE(count, 16);
}

}  // namespace
}  // namespace covey::config
