// The layers' include directions: every `#include "covey/..."` under covey/ goes from a layer to one
// it uses (directly or through others), and only the learning layers include LibTorch. The shared
// libraries' --no-undefined links catch a new edge between compiled symbols; this test also catches
// one through a header alone (an inline function, a type), and names the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// What each layer uses directly (docs/architecture.md draws this graph).
const std::map<std::string, std::vector<std::string>>& direct_uses() {
  static const std::map<std::string, std::vector<std::string>> uses = {
      {"core", {}},
      {"env", {"core"}},
      {"comm", {"env", "core"}},
      {"config", {"env", "core"}},
      {"envs", {"env", "comm"}},  // each family also uses itself, and no other family
      {"nn", {"core", "comm"}},
      {"policy", {"env", "comm", "nn"}},
      {"rl", {"env", "nn", "policy"}},
      {"algos", {"rl", "config"}},
      {"eval", {"rl"}},
      {"train", {"algos", "eval", "config"}},
  };
  return uses;
}

std::set<std::string> reachable(const std::string& layer) {
  std::set<std::string> seen;
  std::vector<std::string> todo = {layer};
  while (!todo.empty()) {
    const std::string l = todo.back();
    todo.pop_back();
    if (!seen.insert(l).second) continue;
    for (const auto& u : direct_uses().at(l)) todo.push_back(u);
  }
  return seen;
}

const std::set<std::string> kTorchLayers = {"nn", "policy", "rl", "algos", "eval", "train"};

struct Include {
  std::string file;
  int line;
  std::string target;  // the path inside the quotes or brackets
};

// The path inside an include line's quotes or brackets, or "" for any other line. (Parsed by
// hand: std::regex trips GCC 12's -Wmaybe-uninitialized under the sanitizers.)
std::string included_path(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return "";
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return "";
  i = line.find_first_of("<\"", i + 7);
  if (i == std::string::npos) return "";
  const size_t end = line.find_first_of(">\"", i + 1);
  return end == std::string::npos ? "" : line.substr(i + 1, end - i - 1);
}

std::vector<Include> includes_of(const fs::path& file, const fs::path& root) {
  std::vector<Include> out;
  std::ifstream in(file);
  std::string text;
  int n = 0;
  while (std::getline(in, text)) {
    ++n;
    const std::string target = included_path(text);
    if (!target.empty()) out.push_back({fs::relative(file, root).string(), n, target});
  }
  return out;
}

// "covey/envs/mpe/world.h" -> layer "envs", family "mpe"; "covey/nn/mlp.h" -> "nn".
std::pair<std::string, std::string> layer_of(const std::string& path) {
  const fs::path p(path);
  auto it = p.begin();
  if (it == p.end() || *it != "covey") return {"", ""};
  if (++it == p.end()) return {"", ""};
  const std::string layer = it->string();
  std::string family;
  if (layer == "envs" && ++it != p.end()) family = it->string();
  return {layer, family};
}

std::vector<fs::path> library_sources(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root / "covey")) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cpp")) files.push_back(e.path());
  }
  return files;
}

TEST(Layers, EveryIncludeGoesToALayerItUses) {
  const fs::path root(COVEY_SOURCE_DIR);
  const auto files = library_sources(root);
  ASSERT_GT(files.size(), 50u) << "no library sources under " << root;
  std::vector<std::string> violations;
  for (const auto& f : files) {
    const auto [from, from_family] = layer_of(fs::relative(f, root).string());
    ASSERT_TRUE(direct_uses().count(from)) << f << " is in no known layer: add it to this test and "
                                           << "docs/architecture.md";
    const auto allowed = reachable(from);
    for (const auto& inc : includes_of(f, root)) {
      const auto [to, to_family] = layer_of(inc.target);
      const std::string where = inc.file + ":" + std::to_string(inc.line) + " includes " + inc.target;
      if (!to.empty()) {
        if (!allowed.count(to)) violations.push_back(where + " (" + from + " does not use " + to + ")");
        if (from == "envs" && to == "envs" && to_family != from_family) {
          violations.push_back(where + " (one env family includes another)");
        }
        if (from != "envs" && to == "envs") violations.push_back(where + " (only apps and tests name env families)");
      }
      const bool torch = inc.target.rfind("torch/", 0) == 0 || inc.target.rfind("ATen/", 0) == 0 ||
                         inc.target.rfind("c10/", 0) == 0;
      if (torch && !kTorchLayers.count(from)) violations.push_back(where + " (" + from + " never includes LibTorch)");
    }
  }
  std::string all;
  for (const auto& v : violations) all += "\n  " + v;
  EXPECT_TRUE(violations.empty()) << violations.size() << " include(s) against the layers:" << all;
}

// The test itself must see a violation: a file of one layer including a layer above it.
TEST(Layers, TheGraphRejectsAnUpwardEdge) {
  EXPECT_TRUE(reachable("train").count("core"));
  EXPECT_TRUE(reachable("rl").count("comm"));
  EXPECT_FALSE(reachable("env").count("comm"));
  EXPECT_FALSE(reachable("eval").count("algos"));
  EXPECT_FALSE(reachable("algos").count("eval"));
  EXPECT_FALSE(reachable("algos").count("train"));
  EXPECT_EQ(layer_of("covey/envs/mpe/world.h"), std::make_pair(std::string("envs"), std::string("mpe")));
  EXPECT_EQ(layer_of("nlohmann/json.hpp").first, "");
  EXPECT_EQ(included_path("#include \"covey/nn/mlp.h\"  // why"), "covey/nn/mlp.h");
  EXPECT_EQ(included_path("  #  include <torch/torch.h>"), "torch/torch.h");
  EXPECT_EQ(included_path("// #include is how a file names another"), "");
}

}  // namespace
