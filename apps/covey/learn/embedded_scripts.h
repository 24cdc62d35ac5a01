// The JavaScript compiled into covey for `covey render` (CMakeLists.txt generates the table from
// the files): the generic drawing (covey/env/draw.js), each env family's drawing
// (covey/envs/<family>/draw.js) and the player around them (apps/covey/learn/replay_page.js).
#pragma once

#include <vector>

namespace covey::cli {

struct EmbeddedScript {
  const char* path;  // the source file, relative to the repository: "covey/envs/mpe/draw.js"
  const char* text;
};

const std::vector<EmbeddedScript>& embedded_scripts();

}  // namespace covey::cli
