#!/usr/bin/env bash
# make test's check that covey works as an installed package (docs/deploy.md): install the build
# into a fresh prefix, build examples/deploy against it with find_package(covey), train a small
# team with the installed program, export it, and run it with the example; then compile a
# simulator-only program from covey-envs.pc with pkg-config alone.
#
# Usage: tests/deploy/install_and_run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "deploy check: $*" >&2; exit 1; }
quiet() { "$@" >"$work/step.log" 2>&1 || { cat "$work/step.log" >&2; fail "failed: $*"; }; }

quiet cmake --install "$build" --prefix "$work/prefix"
quiet cmake -S "$src/examples/deploy" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release
quiet cmake --build "$work/example"

covey="$work/prefix/bin/covey"
quiet "$covey" train "$src/configs/mappo_simple_spread.toml" --set train.total_env_steps=2400 \
  --set train.eval_every=0 --set train.final_eval_episodes=2 --set train.checkpoint_every=2400 \
  --run-dir "$work/run" --quiet
quiet "$covey" export "$work/run" --out "$work/team.covey"
"$work/example/deploy" "$work/team.covey" 3 >"$work/deploy.out" 2>&1 || { cat "$work/deploy.out" >&2; fail "the example failed"; }
grep -Eq '^agent: mean return per agent -[0-9]+\.[0-9]+ over 3 episodes$' "$work/deploy.out" ||
  { cat "$work/deploy.out" >&2; fail "the example printed no return"; }

# pkg-config alone, no CMake: the simulators.
cat >"$work/envs.cpp" <<'CPP'
#include <cstdio>
#include "covey/env/vector_env.h"
int main() {
  covey::VectorEnv env(covey::EnvFactory("mpe/simple_spread", {}), 2, 1);
  env.step();
  std::printf("%zu\n", env.group(0).obs.size());
}
CPP
export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
quiet g++ "$work/envs.cpp" -o "$work/envs" $(pkg-config --cflags --libs covey-envs)
[[ "$("$work/envs")" == 108 ]] || fail "the pkg-config program read $("$work/envs") observation values, expected 108"
echo "deploy check: installed, built the example against the package, ran an exported team, and built from pkg-config"
