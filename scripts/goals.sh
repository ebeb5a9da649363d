# Sourced by scripts/reproduce.sh: the goals a protocol's localisation table is judged by (issue #7: ours on unseen
# airways, lite profile, 2 CPU cores), each said met or missed below the table.
# goals_line: one line from the rows of the table, in the associative arrays row_ate, row_sr5, row_sr10 and row_hz
# (mm, %, %, Hz) by row label ("ours", "ours w/o E", ...). The bounds ("true depth + R", "ours, true ego-motion")
# are not methods ours must beat.
holds() { awk -v a="$1" -v b="$3" "BEGIN {exit !(a $2 b)}"; }  # A OP B, numbers
verdict() { holds "$@" && echo met || echo "**missed**"; }
goals_line() {
  local label best="" lowest="lowest ATE met" registration="registration alone (ours w/o E) not run"
  if [ -z "${row_ate[ours]:-}" ]; then echo "**Goals:** ours not run."; return; fi
  for label in "${!row_ate[@]}"; do
    case $label in ours|"true depth + R"|"ours, true ego-motion") continue ;; esac
    if [ -z "$best" ] || holds "${row_ate[$label]}" '<' "${row_ate[$best]}"; then best=$label; fi
  done
  [ -z "$best" ] ||
    lowest="lowest ATE $(verdict "${row_ate[ours]}" '<' "${row_ate[$best]}") (the best other: $best, ${row_ate[$best]} mm)"
  [ -z "${row_hz[ours w/o E]:-}" ] ||
    registration="registration alone (ours w/o E) ${row_hz[ours w/o E]} Hz $(verdict "${row_hz[ours w/o E]}" '>=' 10)"
  echo "**Goals** (ours; ATE <= 3 mm, SR-5 >= 85 %, SR-10 >= 98 %, the lowest ATE of the methods, tracker >= 30 Hz," \
       "registration >= 10 Hz): ATE ${row_ate[ours]} mm $(verdict "${row_ate[ours]}" '<=' 3);" \
       "SR-5 ${row_sr5[ours]} % $(verdict "${row_sr5[ours]}" '>=' 85);" \
       "SR-10 ${row_sr10[ours]} % $(verdict "${row_sr10[ours]}" '>=' 98); $lowest;" \
       "tracker ${row_hz[ours]} Hz $(verdict "${row_hz[ours]}" '>=' 30); $registration (offline rates, the depth net included)."
}
