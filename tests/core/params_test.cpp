#include "covey/core/params.h"

#include <gtest/gtest.h>

#include "covey/core/error.h"

namespace covey {
namespace {

std::vector<ParamDef> defs() {
  return {ParamDef::integer("N", 3, 1, 64, "agents"), ParamDef::real("local_ratio", 0.5, 0.0, 1.0, "mix"),
          ParamDef::boolean("continuous_actions", false, "box actions")};
}

std::string error_of(const std::map<std::string, std::string>& given) {
  try {
    resolve_params("env test", defs(), given);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, DefaultsApplyWhenNothingIsGiven) {
  const ParamValues v = resolve_params("env test", defs(), {});
  EXPECT_EQ(v.get_int("N"), 3);
  EXPECT_DOUBLE_EQ(v.get_double("local_ratio"), 0.5);
  EXPECT_FALSE(v.get_bool("continuous_actions"));
  EXPECT_EQ(v.describe(), "N=3 local_ratio=0.5 continuous_actions=false");
}

TEST(Params, GivenValuesAreParsedByType) {
  const ParamValues v =
      resolve_params("env test", defs(), {{"N", "5"}, {"local_ratio", "0.25"}, {"continuous_actions", "true"}});
  EXPECT_EQ(v.get_int("N"), 5);
  EXPECT_DOUBLE_EQ(v.get_double("local_ratio"), 0.25);
  EXPECT_TRUE(v.get_bool("continuous_actions"));
}

TEST(Params, TextIsKeptAsGivenAndDescribedLikeTheOthers) {
  const std::vector<ParamDef> with_text = {ParamDef::integer("N", 3, 1, 64, "agents"),
                                           ParamDef::text("graph", "", "who hears whom")};
  const ParamValues by_default = resolve_params("env test", with_text, {});
  EXPECT_EQ(by_default.get_text("graph"), "");
  const ParamValues given = resolve_params("env test", with_text, {{"graph", "1; 0,2; 1"}});
  EXPECT_EQ(given.get_text("graph"), "1; 0,2; 1");
  EXPECT_EQ(given.text("graph"), "1; 0,2; 1");
  EXPECT_EQ(given.describe(), "N=3 graph=1; 0,2; 1");
  EXPECT_EQ(with_text[1].type_name(), "text");
  EXPECT_THROW(given.get_int("graph"), std::logic_error);  // asked with the wrong type: a programming error
}

TEST(Params, UnknownNameListsValidOnesAndSuggestsNearest) {
  const std::string e = error_of({{"locl_ratio", "0.3"}});
  EXPECT_NE(e.find("unknown parameter 'locl_ratio'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'local_ratio'"), std::string::npos) << e;
  EXPECT_NE(e.find("N, local_ratio, continuous_actions"), std::string::npos) << e;
}

TEST(Params, BadValuesNameTheParameterAndValue) {
  EXPECT_NE(error_of({{"N", "three"}}).find("N=three is not an integer"), std::string::npos);
  EXPECT_NE(error_of({{"N", "3.5"}}).find("N=3.5 is not an integer"), std::string::npos);
  EXPECT_NE(error_of({{"N", "0"}}).find("N=0 is out of range [1, 64]"), std::string::npos);
  EXPECT_NE(error_of({{"local_ratio", "nan"}}).find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of({{"local_ratio", "1.5"}}).find("out of range"), std::string::npos);
  EXPECT_NE(error_of({{"continuous_actions", "yes"}}).find("is not a bool"), std::string::npos);
  EXPECT_NE(error_of({{"N", ""}}).find("is not an integer"), std::string::npos);
}

TEST(Params, AssignmentParsing) {
  std::map<std::string, std::string> m;
  parse_param_assignment("N=5", m);
  parse_param_assignment("name=a=b", m);
  EXPECT_EQ(m["N"], "5");
  EXPECT_EQ(m["name"], "a=b");
  EXPECT_THROW(parse_param_assignment("N=6", m), InputError);
  EXPECT_THROW(parse_param_assignment("novalue", m), InputError);
  EXPECT_THROW(parse_param_assignment("=3", m), InputError);
}

TEST(Params, NearestName) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(nearest_name("max_cycle", {"N", "max_cycles"}), "max_cycles");
  EXPECT_EQ(nearest_name("zzzzzz", {"N", "max_cycles"}), "");
}

}  // namespace
}  // namespace covey
