# Sourced by the scripts that track simulated sequences and read the reports (choose-epoch.sh, reproduce.sh).
# json FILE KEY: the number KEY has at the top of FILE, a JSON report of `ddvnb-infer eval` or `depth-eval`; nothing
# when it is null (a mean over nothing) or missing, so that means over several reports leave it out.
json() { jq -r --arg k "$2" '.[$k] | numbers' "$1"; }
average() {  # [DECIMALS]: the mean of the numbers on stdin, one a line; n/a when there are none
  awk -v d="${1:-2}" '{s += $1; n++} END {if (n) printf "%." d "f", s / n; else printf "n/a"}'
}
# mean_by FUNCTION ARGS... -- FILES...: the mean of `FUNCTION FILE ARGS...` over FILES (n/a when none has one).
mean_by() {
  local function=$1 args=() f; shift
  while [ $# -gt 0 ] && [ "$1" != -- ]; do args+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  for f in "$@"; do "$function" "$f" "${args[@]}"; done | average
}
mean_of() {  # FILES... KEY: the mean of KEY over the reports FILES (2 decimals; n/a when none has it)
  mean_by json "${*: -1}" -- "${@:1:$#-1}"
}
# generation_of FILE GROUP KEY: KEY of the airway-generation group GROUP ("trachea (0)", "1-2", "3-4", "5+") in
# an eval report's "by_generation" object; nothing where the report has no such group or the figure is null.
generation_of() { jq -r --arg g "$2" --arg k "$3" '.by_generation[$g][$k] // empty' "$1"; }
# past_trachea FILE KEY: the frame-weighted mean of KEY over the groups beyond the trachea that have it; nothing
# without them.
past_trachea() {
  jq -r --arg k "$2" '[(.by_generation // {}) | to_entries[]
                       | select(.key != "trachea (0)" and .value.frames > 0 and .value[$k] != null) | .value]
                      | if length == 0 then empty else (map(.frames * .[$k]) | add) / (map(.frames) | add) end' "$1"
}
# tracker_losses LOG: "LOST RECOVERIES SLOWEST UNRECOVERED" (frames lost, recoveries, the frames the slowest took,
# frames still lost at the end) from the `tracker:` line of a `ddvnb-infer track` log.
tracker_losses() {
  sed -n 's/.*tracker: .* \([0-9]*\) frames lost, \([0-9]*\) recoveries\(.*\)/\1 \2 \3/p' "$1" | tail -1 |
    awk '{slowest = 0; unrecovered = 0
          if (match($0, /within [0-9]+ frames/)) slowest = substr($0, RSTART + 7, RLENGTH - 14)
          if (match($0, /lost for the last [0-9]+ frames/)) unrecovered = substr($0, RSTART + 18, RLENGTH - 25)
          print $1, $2, slowest + 0, unrecovered + 0}'
}
# Kept results (tracks, depth maps) are of the nets, configs and sequences they were made from; these tell when
# those changed.
# sequence_inputs SEQUENCE...: the files that say which simulated sequences they are (true poses, camera), a line each.
sequence_inputs() { local s; for s in "$@"; do printf '%s\n' "$s/poses.txt" "$s/camera.yaml"; done; }
# made_from DIR FILES...: whether DIR was made from FILES as they are now (a checksum in DIR/inputs.sha1; a DIR
# kept from before the record counts, as it holds no other).
inputs_sum() { cat "$@" | sha1sum | cut -d' ' -f1; }
made_from() {
  local dir=$1; shift
  [ ! -f "$dir/inputs.sha1" ] || [ "$(cat "$dir/inputs.sha1")" = "$(inputs_sum "$@")" ]
}
# fresh_results DIR FILES...: empties DIR unless it was made from FILES as they are now, then records them.
fresh_results() {
  local dir=$1 f; shift
  for f in "$@"; do [ -f "$f" ] || { echo "$f: missing" >&2; return 1; }; done
  made_from "$dir" "$@" ||
    { echo "$dir: made from other nets, configs or sequences than now; made again" >&2; rm -rf "$dir"; }
  mkdir -p "$dir" && inputs_sum "$@" > "$dir/inputs.sha1"
}
# generation_row LABEL REPORTS...: a markdown row of reproduce.sh's by-generation table: ATE / SR-5 by group,
# rotation / roll past the trachea, mean frames lost a run, recoveries (the slowest), mean frames lost at the end;
# each report's track log is beside it (NAME.json, NAME.log).
generation_row() {
  local label=$1 group cells="" f; shift
  for group in "trachea (0)" 1-2 3-4 5+; do
    cells+=" $(mean_by generation_of "$group" ate_mean_mm -- "$@") / $(mean_by generation_of "$group" sr5_percent -- "$@") |"
  done
  local losses; losses=$(for f in "$@"; do tracker_losses "${f%.json}.log"; done |
    awk '{lost += $1; recovered += $2; if ($3 > slowest) slowest = $3; end += $4; n++}
         END {if (n) printf "%.1f | %d (%d) | %.1f", lost / n, recovered, slowest, end / n; else printf "n/a | n/a | n/a"}')
  echo "| $label |$cells $(mean_by past_trachea rotation_mean_deg -- "$@") / $(mean_by past_trachea roll_mean_deg -- "$@") | $losses |"
}

# track_sequence INFER TRACK_CONFIG SEQUENCE OUT [TRACK_ARGS...]: tracks a simulated sequence (its airway.ply one
# folder up) from its true first pose into OUT.txt (log OUT.log) and evaluates it against the true poses into
# OUT.json; prints one line and fails when either step does. OUT.json appears only complete.
track_sequence() {
  local infer=$1 config=$2 seq=$3 out=$4; shift 4
  track_from "$infer" "$config" "$seq" "$seq/poses.txt" "$out" "$@"
}
# track_from INFER TRACK_CONFIG SEQUENCE INIT_POSES OUT [TRACK_ARGS...]: the same from INIT_POSES' first pose
# (INIT_POSES empty: from none, the tracker finds it in the trachea).
track_from() {
  local infer=$1 config=$2 seq=$3 init=$4 out=$5; shift 5
  local init_args=(); [ -z "$init" ] || init_args=(--init-pose "$init")
  "$infer" track --config "$config" --airway "$(dirname "$seq")/airway.ply" --camera "$seq/camera.yaml" \
    --frames "$seq/rgb" "${init_args[@]}" --out "$out.txt" "$@" >/dev/null 2>"$out.log" ||
    { echo "tracking $seq failed, see $out.log" >&2; return 1; }
  evaluate_track "$infer" "$seq" "$out"
}
# moved_start POSES K: POSES with the first position moved by 0.01 mm along the K-th diagonal of a cube (K 1-8,
# the signs of x, y, z from K-1's binary digits), the rest as it is. A start that no one could tell from the true
# one: the dual loop's track can still end millimetres apart (docs/tuning.md), so a table tracks several.
moved_start() {
  awk -v k="$2" 'BEGIN {s = 0.01 / sqrt(3); b = k - 1
                        dx = b % 2 ? s : -s; dy = int(b / 2) % 2 ? s : -s; dz = int(b / 4) % 2 ? s : -s}
    /^#/ {print; next}
    !moved {printf "%s %.12f %.12f %.12f %s %s %s %s\n", $1, $2 + dx, $3 + dy, $4 + dz, $5, $6, $7, $8; moved = 1; next}
    {print}' "$1"
}
# evaluate_track INFER SEQUENCE OUT: OUT.txt against SEQUENCE's true poses into OUT.json, also by airway generation
# (its "by_generation" object) where the airway's centerline.yaml is one folder up.
evaluate_track() {
  local centerline=(); [ ! -f "$(dirname "$2")/centerline.yaml" ] || centerline=(--centerline "$(dirname "$2")/centerline.yaml")
  "$1" eval --gt "$2/poses.txt" --est "$3.txt" "${centerline[@]}" --out "$3.json.tmp" >/dev/null ||
    { echo "evaluating $3.txt failed" >&2; return 1; }
  mv "$3.json.tmp" "$3.json"
}
