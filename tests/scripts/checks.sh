# What the script tests share (sourced): $work, a scratch directory removed at exit; check NAME
# CONDITION, which evaluates CONDITION and prints ok or FAILED; checks_done, the exit status.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAILED: $1 ($2)"; failures=$((failures + 1)); fi; }
checks_done() {
  [ "$failures" = 0 ] || { echo "$failures check(s) failed"; exit 1; }
  echo "all checks passed"
}
