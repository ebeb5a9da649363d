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

finish() {
  if [ $failures -eq 0 ]; then echo "1 passed, 0 failed"; else echo "0 passed, 1 failed"; exit 1; fi
}
