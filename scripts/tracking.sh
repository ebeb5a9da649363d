# Sourced by the scripts that track simulated sequences and read the reports (choose-epoch.sh, reproduce.sh).
# json FILE KEY: the number KEY has in FILE, a flat JSON report of `ddvnb-infer eval` or `depth-eval`; nothing
# when it is null (a mean over nothing), so that means over several reports leave it out.
json() { sed -n "s/.*\"$2\": \([-0-9.e+naif]*\),\{0,1\}$/\1/p" "$1"; }
average() {  # [DECIMALS]: the mean of the numbers on stdin, one a line; n/a when there are none
  awk -v d="${1:-2}" '{s += $1; n++} END {if (n) printf "%." d "f", s / n; else printf "n/a"}'
}
mean_of() {  # FILES... KEY: the mean of KEY over the reports FILES (2 decimals; n/a when none has it)
  local key=${*: -1}
  for f in "${@:1:$#-1}"; do json "$f" "$key"; done | average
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
# track_sequence INFER TRACK_CONFIG SEQUENCE OUT [TRACK_ARGS...]: tracks a simulated sequence (its airway.ply one
# folder up) from its true first pose into OUT.txt (log OUT.log) and evaluates it against the true poses into
# OUT.json; prints one line and fails when either step does. OUT.json appears only complete.
track_sequence() {
  local infer=$1 config=$2 seq=$3 out=$4; shift 4
  track_from "$infer" "$config" "$seq" "$seq/poses.txt" "$out" "$@"
}
# track_from INFER TRACK_CONFIG SEQUENCE INIT_POSES OUT [TRACK_ARGS...]: the same from INIT_POSES' first pose.
track_from() {
  local infer=$1 config=$2 seq=$3 init=$4 out=$5; shift 5
  "$infer" track --config "$config" --airway "$(dirname "$seq")/airway.ply" --camera "$seq/camera.yaml" \
    --frames "$seq/rgb" --init-pose "$init" --out "$out.txt" "$@" >/dev/null 2>"$out.log" ||
    { echo "tracking $seq failed, see $out.log" >&2; return 1; }
  evaluate_track "$infer" "$seq" "$out"
}
# moved_start POSES K: POSES with the first position moved by 0.01 mm along the K-th diagonal of a cube (K 1-8,
# the signs of x, y, z from K-1's binary digits), the rest as it is. A start that no one could tell from the true
# one: the dual loop's track can still end millimetres apart (docs/results.md), so a table tracks several.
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
