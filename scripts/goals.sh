# Sourced by scripts/reproduce.sh: the goals a protocol's localisation table is judged by (issue #7: ours on unseen
# airways, lite profile, 2 CPU cores), each said met or missed below the table.
# goals_line: one line from the rows of the table, in the associative arrays row_ate, row_sr5, row_sr10 and row_hz
# (mm, %, %, Hz) by row label ("ours", "ours w/o E", ...). The bounds ("true depth + R", "ours, true ego-motion")
# are not methods ours must beat; the flow ego-motion rows (an extension) are not rows the paper's ours must beat.
# A figure no report had a value for is n/a (scripts/tracking.sh's average): never met, and said so.
is_number() { [[ $1 =~ ^-?[0-9]+(\.[0-9]*)?$ ]]; }
holds() { is_number "$1" && is_number "$3" && awk -v a="$1" -v b="$3" "BEGIN {exit !(a $2 b)}"; }  # A OP B
verdict() { if ! is_number "$1"; then echo "**not measured**"; elif holds "$@"; then echo met; else echo "**missed**"; fi; }
goals_line() {  # [LABEL]: the row judged, "ours" (the paper's dual loop) unless given
  local judged=${1:-ours} label best="" lowest="lowest ATE met" registration="registration alone (ours w/o E) not run"
  if [ -z "${row_ate[$judged]:-}" ]; then echo "**Goals:** $judged not run."; return; fi
  for label in "${!row_ate[@]}"; do
    case $label in "$judged"|"true depth + R"|"ours, true ego-motion") continue ;; esac
    # The flow ego-motion rows extend the paper's method: the paper's rows are judged among themselves.
    [[ $label == *"flow ego-motion"* && $judged != *"flow ego-motion"* ]] && continue
    is_number "${row_ate[$label]}" || continue
    if [ -z "$best" ] || holds "${row_ate[$label]}" '<' "${row_ate[$best]}"; then best=$label; fi
  done
  [ -z "$best" ] ||
    lowest="lowest ATE $(verdict "${row_ate[$judged]}" '<' "${row_ate[$best]}") (the best other: $best, ${row_ate[$best]} mm)"
  [ -z "${row_hz[ours w/o E]:-}" ] ||
    registration="registration alone (ours w/o E) ${row_hz[ours w/o E]} Hz $(verdict "${row_hz[ours w/o E]}" '>=' 10)"
  echo "**Goals** ($judged; ATE <= 3 mm, SR-5 >= 85 %, SR-10 >= 98 %, the lowest ATE of the methods, tracker >= 30 Hz," \
       "registration >= 10 Hz): ATE ${row_ate[$judged]} mm $(verdict "${row_ate[$judged]}" '<=' 3);" \
       "SR-5 ${row_sr5[$judged]} % $(verdict "${row_sr5[$judged]}" '>=' 85);" \
       "SR-10 ${row_sr10[$judged]} % $(verdict "${row_sr10[$judged]}" '>=' 98); $lowest;" \
       "tracker ${row_hz[$judged]} Hz $(verdict "${row_hz[$judged]}" '>=' 30); $registration (offline rates, the depth net included)."
}
