#!/usr/bin/env bash
# scripts/soak.sh (make soak) against a stand-in for covey train that writes checkpoints and
# metrics rows twice a second and holds flat memory, grows it, or dies: a flat run passes with its
# checkpoints counted (deleted ones too), growth fails the soak, a run that dies fails it at once,
# and bad durations exit 2.
#
# usage: tests/scripts/soak_test.sh SOURCE_DIR
set -uo pipefail
src=${1:?usage: soak_test.sh SOURCE_DIR}
# shellcheck source=tests/scripts/checks.sh
source "$src/tests/scripts/checks.sh"

mkdir -p "$work/build"
cat > "$work/build/covey" <<'FAKE'
#!/usr/bin/env python3
# covey train CONFIG ... --run-dir DIR; FAKE_MODE: flat, grow (20 MB more every half second), die
import os, shutil, sys, time
run = sys.argv[sys.argv.index("--run-dir") + 1]
os.makedirs(os.path.join(run, "checkpoints"))
with open(os.path.join(run, "metrics.csv"), "w") as f:
    f.write("env_steps,updates\n")
mode, held, step = os.environ["FAKE_MODE"], [], 0
if mode == "die":
    sys.exit(1)
while True:
    step += 1000
    os.makedirs(os.path.join(run, "checkpoints", "%012d" % step))
    for old in sorted(os.listdir(os.path.join(run, "checkpoints")))[:-3]:
        shutil.rmtree(os.path.join(run, "checkpoints", old))
    with open(os.path.join(run, "metrics.csv"), "a") as f:
        f.write("%d,%d\n" % (step, step // 1000))
    if mode == "grow":
        held.append(bytearray(20 << 20))
    time.sleep(0.5)
FAKE
chmod +x "$work/build/covey"
soak() { (cd "$src" && SOAK_SECONDS=6 SAMPLE_SECONDS=1 WARMUP_SECONDS=1 FAKE_MODE=$1 scripts/soak.sh "$work/build" "$work/$1") > "$work/$1.log" 2>&1; }

soak flat; status=$?
check "a flat run passes" '[ $status = 0 ] && [ "$(grep -c "| pass |" "$work/flat/summary.md")" = 2 ]'
check "a sample about every second" '[ "$(tail -n +2 "$work/flat/mappo_simple_spread/memory.csv" | wc -l)" -ge 3 ]'
written=$(tail -n 1 "$work/flat/mappo_simple_spread/memory.csv" | cut -d, -f4)
check "deleted checkpoints still counted ($written written, 3 kept)" '[ "$written" -gt 3 ]'
check "metrics.csv's last env-steps" '[ "$(tail -n 1 "$work/flat/mappo_simple_spread/memory.csv" | cut -d, -f5)" -gt 0 ]'

soak grow; status=$?
check "growing memory fails" '[ $status = 1 ] && grep -q "| fail |" "$work/grow/summary.md"'

soak die; status=$?
check "a run that dies fails, naming itself" '[ $status = 1 ] && grep -q "stopped after" "$work/die.log"'

(cd "$src" && SOAK_SECONDS=10 WARMUP_SECONDS=10 scripts/soak.sh "$work/build" "$work/bad") > "$work/bad.log" 2>&1; status=$?
check "warm-up as long as the soak exits 2" '[ $status = 2 ] && grep -q WARMUP_SECONDS "$work/bad.log"'
(cd "$src" && SAMPLE_SECONDS=x scripts/soak.sh "$work/build" "$work/bad") > "$work/bad.log" 2>&1; status=$?
check "a bad sample interval exits 2 naming it" '[ $status = 2 ] && grep -q "sample seconds" "$work/bad.log"'

checks_done
