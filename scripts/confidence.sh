#!/usr/bin/env bash
# How the tracker's per-frame confidence relates to its error: tracks (OUT.txt, with OUT_frames.csv beside it) of
# simulated sequences against their poses.txt, the frames binned by confidence, each bin's share of the frames,
# share within 5 mm and median position error. Prints a Markdown table.
#   scripts/confidence.sh TRACK.txt POSES.txt [TRACK.txt POSES.txt ...]
# A track's frames are paired with the poses by timestamp (a track of every frame, or a live track's subset).
set -euo pipefail
[ $# -ge 2 ] && [ $(($# % 2)) -eq 0 ] || { echo "usage: scripts/confidence.sh TRACK.txt POSES.txt [...]" >&2; exit 2; }
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
while [ $# -gt 0 ]; do
  track=$1 poses=$2; shift 2
  frames=${track%.txt}_frames.csv
  for f in "$track" "$poses" "$frames"; do [ -f "$f" ] || { echo "scripts/confidence.sh: $f: no such file" >&2; exit 2; }; done
  # confidence and error for each tracked frame: the truth by timestamp, the confidence by the frame's row
  awk -v frames="$frames" '
    BEGIN { FS = ","; getline header < frames; n = split(header, names, ",")
            for (i = 1; i <= n; i++) if (names[i] == "confidence") column = i
            if (!column) { print frames ": no confidence column" > "/dev/stderr"; exit 2 }
            while ((getline line < frames) > 0) { split(line, v, ","); confidence[++rows] = v[column] }
            FS = " " }
    /^#/ || NF < 8 { next }
    FILENAME == ARGV[1] { truth[sprintf("%.6f", $1)] = $2 " " $3 " " $4; next }
    { k = sprintf("%.6f", $1); ++frame
      if (!(k in truth)) { print FILENAME ": timestamp " $1 " not in the poses" > "/dev/stderr"; exit 2 }
      split(truth[k], t, " "); print confidence[frame], sqrt(($2 - t[1])^2 + ($3 - t[2])^2 + ($4 - t[3])^2) }
  ' "$poses" "$track" >>"$rows"
done
echo "| confidence | frames | within 5 mm | median error |"
echo "|---|---|---|---|"
total=$(wc -l <"$rows")
for bin in "0 0 0" "(0,0.25) 0 0.25" "[0.25,0.5) 0.25 0.5" "[0.5,0.75) 0.5 0.75" "[0.75,1] 0.75 1.01"; do
  read -r label low high <<<"$bin"
  awk -v lo="$low" -v hi="$high" -v zero="$([ "$label" = 0 ] && echo 1 || echo 0)" \
    'zero ? $1 == 0 : ($1 > lo || (lo > 0 && $1 == lo)) && $1 < hi { print $2 }' "$rows" | sort -g |
    awk -v label="$label" -v total="$total" '{ e[NR] = $1; if ($1 <= 5) near++ }
      END { if (NR) printf "| %s | %.0f %% | %.1f %% | %.2f mm |\n", label, 100 * NR / total, 100 * near / NR, e[int((NR + 1) / 2)] }'
done
