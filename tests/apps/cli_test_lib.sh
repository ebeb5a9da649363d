# Shared by the command-line tests: a scratch folder, failure counting, and expect_error.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error "words..." -- command...: exit code 2, exactly one stderr line, containing every word.
expect_error() {
  local words=() ; while [ "$1" != "--" ]; do words+=("$1"); shift; done; shift
  "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "exit $rc (want 2): $*"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "stderr is not one line: $* :: $(cat "$work/err")"
  for w in "${words[@]}"; do grep -qF -- "$w" "$work/err" || fail "stderr lacks '$w': $(cat "$work/err")"; done
}

# small_sequence SIM FRAMES: in $work, a 64 px camera (camera.yaml), a generated airway (seed 4, to generation 4:
# airway/, with sim.yaml) and a path of FRAMES frames from its trachea (poses.txt) rendered with RGB (seq/).
small_sequence() {
  local sim=$1 frames=$2
  printf 'width: 64\nheight: 64\nfx: 26.1\nfy: 26.1\ncx: 31.5\ncy: 31.5\n' >"$work/camera.yaml"
  printf 'dataset: {cases: 1, sequences_per_case: 1, seed: 4, camera: %s}\nairway: {max_generation: 4}\nmesher: {voxel_mm: 1.0}\npath: {frames: %d}\n' \
    "$work/camera.yaml" "$frames" >"$work/sim.yaml"
  "$sim" airway --seed 4 --config "$work/sim.yaml" --out "$work/airway" 2>/dev/null || fail "airway"
  "$sim" path --airway "$work/airway" --config "$work/sim.yaml" --out "$work/poses.txt" --seed 1 2>/dev/null || fail "path"
  "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/poses.txt" --camera "$work/camera.yaml" \
    --out "$work/seq" --rgb 2>/dev/null || fail "render"
}

# bounded BINARY: the path of a wrapper that runs BINARY under a time limit (CLI_TEST_LIMIT_S, default 300 s). A
# command that hangs then fails the test and is named (in $work/hung, printed by finish) where ctest's own timeout
# would end the whole script and name nothing.
bounded() {
  local binary limit=${CLI_TEST_LIMIT_S:-300} wrapper
  binary=$(printf %q "$1")
  wrapper="$work/bounded/$(basename "$1")"
  mkdir -p "$work/bounded"
  cat >"$wrapper" <<WRAPPER
#!/usr/bin/env bash
timeout -k 10 $limit $binary "\$@"
rc=\$?
[ \$rc -eq 124 ] && echo "hung, killed after $limit s: $binary \$*" >>"$work/hung"
exit \$rc
WRAPPER
  chmod +x "$wrapper"
  echo "$wrapper"
}

# interrupt_when_tracking PID SECONDS: Ctrl-C (SIGINT) to a `ddvnb-infer track` SECONDS after it has begun tracking,
# which is when it catches SIGINT (/proc/PID/status, SigCgt): what it loads first takes a loaded machine longer than
# a fixed wait, and a background job ignores SIGINT until then. Then its exit code; 124 where it never caught it
# (60 s) or ended first.
interrupt_when_tracking() {
  local pid=$1 seconds=$2 waited=0 caught
  while :; do
    caught=$(awk '/^SigCgt:/ { print $2 }' "/proc/$pid/status" 2>/dev/null)
    [ -n "$caught" ] && [ $((0x$caught & 2)) -ne 0 ] && break
    if ! kill -0 "$pid" 2>/dev/null || [ $waited -ge 600 ]; then kill "$pid" 2>/dev/null; wait "$pid"; return 124; fi
    sleep 0.1
    waited=$((waited + 1))
  done
  sleep "$seconds"
  kill -INT "$pid"
  wait "$pid"
}

finish() {
  [ -s "$work/hung" ] && fail "$(cat "$work/hung")"
  if [ $failures -eq 0 ]; then echo "1 passed, 0 failed"; else echo "0 passed, 1 failed"; exit 1; fi
}
