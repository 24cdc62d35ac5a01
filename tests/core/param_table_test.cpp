// ParamTable: one table gives the ParamDefs and the typed struct, and they agree.
#include <gtest/gtest.h>

#include "covey/core/error.h"
#include "covey/core/param_table.h"

namespace covey {
namespace {

struct Example {
  double lr = -1;
  int64_t epochs = -1;
  bool clip = false;
  std::string norm;
  std::string graph;
};

ParamTable<Example> example_table() {
  return ParamTable<Example>()
      .real("lr", &Example::lr, 5e-4, 1e-7, 1.0, "learning rate")
      .integer("epochs", &Example::epochs, 15, 1, 1000, "passes")
      .boolean("clip", &Example::clip, true, "clip")
      .choice("norm", &Example::norm, "none", {"none", "scale"}, "normalisation")
      .text("graph", &Example::graph, "1; 0", "adjacency");
}

TEST(ParamTable, DefaultsComeFromTheTableNotTheStruct) {
  const Example e = example_table().defaults();
  EXPECT_EQ(e.lr, 5e-4);
  EXPECT_EQ(e.epochs, 15);
  EXPECT_TRUE(e.clip);
  EXPECT_EQ(e.norm, "none");
  EXPECT_EQ(e.graph, "1; 0");
}

TEST(ParamTable, ResolvesGivenValuesIntoTheirFields) {
  const auto table = example_table();
  const auto values = resolve_params("algo x", table.defs(),
                                     {{"lr", "0.01"}, {"epochs", "4"}, {"clip", "false"}, {"norm", "scale"}});
  const Example e = table.resolve(values);
  EXPECT_EQ(e.lr, 0.01);
  EXPECT_EQ(e.epochs, 4);
  EXPECT_FALSE(e.clip);
  EXPECT_EQ(e.norm, "scale");
  EXPECT_EQ(e.graph, "1; 0");
}

TEST(ParamTable, TheDefsValidateAsEveryParameterDoes) {
  const auto table = example_table();
  ASSERT_EQ(table.defs().size(), 5u);
  EXPECT_EQ(table.defs()[1].name, "epochs");
  EXPECT_THROW(resolve_params("algo x", table.defs(), {{"epochs", "0"}}), InputError);
  EXPECT_THROW(resolve_params("algo x", table.defs(), {{"lr", "fast"}}), InputError);
  EXPECT_THROW(resolve_params("algo x", table.defs(), {{"epoch", "3"}}), InputError);
}

TEST(ParamTable, ANameDeclaredTwiceIsAProgrammingError) {
  EXPECT_THROW(ParamTable<Example>()
                   .real("lr", &Example::lr, 1e-3, 0, 1, "a")
                   .integer("lr", &Example::epochs, 1, 1, 2, "b"),
               std::logic_error);
}

}  // namespace
}  // namespace covey
