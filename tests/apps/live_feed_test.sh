#!/usr/bin/env bash
# ddvnb-infer track on a live feed, with the shipped lite nets (F+R). A video replayed with --paced at its own frame
# rate stands in for a camera: every frame comes at its time, each is tracked or dropped (counted), the trajectory's
# timestamps are the video's, and every frame tracked has its latency. Replayed faster than the tracker can go, it
# drops frames rather than falling behind. A GStreamer pipeline is a camera like any other; Ctrl-C on a feed writes
# what was tracked; a camera that is not there, or a live feed asked for the true depth, is a one-line error.
set -u
sim=$1
infer=$2
config=$3
models=$4
source "$(dirname "$0")/cli_test_lib.sh"
python=/usr/bin/python3  # Debian's, with python3-opencv (scripts/install-deps.sh): it writes the test's video

small_sequence "$sim" 60
# write_video FPS FILE: the sequence's frames as an MJPG video of that frame rate.
write_video() {
  "$python" - "$work/seq/rgb" "$2" "$1" <<'PY'
import cv2, glob, sys
files = sorted(glob.glob(sys.argv[1] + '/*.png'))
h, w = cv2.imread(files[0]).shape[:2]
video = cv2.VideoWriter(sys.argv[2], cv2.VideoWriter_fourcc(*'MJPG'), float(sys.argv[3]), (w, h))
for f in files:
    video.write(cv2.imread(f))
video.release()
PY
}
write_video 30 "$work/seq.avi" || { fail "cannot write the test video (python3-opencv)"; finish; }
track=(track --config "$config" --models "$models" --airway "$work/airway/airway.ply"
       --camera "$work/camera.yaml" --init-pose "$work/seq/poses.txt")

# live_checks NAME FRAMES FPS: NAME.out says FRAMES arrived; tracked + dropped = FRAMES; the trajectory and the
# frames.csv have a row per frame tracked, at timestamps k / FPS (k increasing), each with a positive latency.
live_checks() {
  local name=$1 frames=$2 fps=$3
  local line tracked dropped
  line=$(grep -o 'live feed: .*' "$work/$name.log")
  [[ "$line" =~ ^live\ feed:\ ([0-9]+)\ frames\ arrived\ \([0-9.]+\ fps\),\ ([0-9]+)\ tracked,\ ([0-9]+)\ dropped$ ]] ||
    { fail "$name: no live feed summary: $(tail -3 "$work/$name.log")"; return; }
  [ "${BASH_REMATCH[1]}" -eq "$frames" ] || fail "$name: ${BASH_REMATCH[1]} frames arrived of $frames"
  tracked=${BASH_REMATCH[2]} dropped=${BASH_REMATCH[3]}
  [ $((tracked + dropped)) -eq "$frames" ] || fail "$name: $tracked tracked + $dropped dropped != $frames"
  [ "$(grep -vc '^#' "$work/$name.txt")" -eq "$tracked" ] || fail "$name: the trajectory is not the $tracked tracked"
  [ "$(($(wc -l <"$work/$name"_frames.csv) - 1))" -eq "$tracked" ] || fail "$name: frames.csv rows != $tracked"
  grep -Eq "^tracker: $tracked frames in .*\)(, $dropped dropped \(no time for them\))?, " "$work/$name.out" ||
    fail "$name: tracker line: $(grep '^tracker' "$work/$name.out")"
  [ "$dropped" -eq 0 ] || grep -q ", $dropped dropped (no time for them)" "$work/$name.out" ||
    fail "$name: the tracker line does not count the $dropped dropped"
  grep -Eq "^latency: median [0-9.]+ ms, p95 [0-9.]+ ms \(a frame.s arrival to its pose, $tracked frames\)$" \
    "$work/$name.out" || fail "$name: latency line: $(grep latency "$work/$name.out")"
  awk -v fps="$fps" '!/^#/ { k = $1 * fps; if (k - int(k + 0.5) > 1e-4 || int(k + 0.5) - k > 1e-4 || (n && k <= last)) bad = 1; last = k; n++ }
                     END { exit bad }' "$work/$name.txt" || fail "$name: timestamps are not increasing frames at $fps fps"
  awk -F, 'NR > 1 && !($NF > 0) {bad = 1} END {exit bad}' "$work/$name"_frames.csv ||
    fail "$name: a frame tracked without a positive latency"
}

# The video at its own rate (30 fps, read from the file): 60 frames take at least 59 / 30 s to come.
"$infer" "${track[@]}" --frames "$work/seq.avi" --paced --out "$work/paced.txt" >"$work/paced.out" 2>"$work/paced.log" ||
  fail "track --paced: $(tail -3 "$work/paced.log")"
live_checks paced 60 30
awk '/^end to end:/ { exit !($7 >= 59 / 30) }' "$work/paced.out" || fail "paced: faster than the video: $(grep '^end' "$work/paced.out")"

# Not paced, a video's timestamps are at its own frame rate too (a copy written at 25 fps), every frame tracked.
write_video 25 "$work/seq25.avi" || fail "cannot write the 25 fps video"
"$infer" "${track[@]}" --frames "$work/seq25.avi" --out "$work/recorded.txt" >/dev/null 2>"$work/recorded.log" ||
  fail "track a video: $(tail -3 "$work/recorded.log")"
[ "$(grep -vc '^#' "$work/recorded.txt")" -eq 60 ] || fail "a recorded video's track is not 60 frames"
awk '!/^#/ { d = $1 - n / 25; if (d > 1e-6 || d < -1e-6) bad = 1; n++ } END { exit bad }' "$work/recorded.txt" || fail "a video's timestamps are not at its 25 fps: $(grep -v '^#' "$work/recorded.txt" | head -3 | cut -d' ' -f1)"

# 60 frames in 0.2 s: the tracker cannot keep up, and drops rather than queues.
"$infer" "${track[@]}" --frames "$work/seq.avi" --paced --fps 300 --out "$work/fast.txt" >"$work/fast.out" \
  2>"$work/fast.log" || fail "track --paced --fps 300: $(tail -3 "$work/fast.log")"
live_checks fast 60 300
grep -Eq "live feed: .*, [1-9][0-9]* dropped$" "$work/fast.log" || fail "fast: nothing dropped: $(grep 'live feed' "$work/fast.log")"

# A GStreamer pipeline: 40 frames of a test pattern at 30 fps, as a camera sends them (timestamps from its first).
pipeline="videotestsrc num-buffers=40 is-live=true pattern=ball ! video/x-raw,width=64,height=64,framerate=30/1 ! videoconvert ! video/x-raw,format=BGR ! appsink"
"$infer" "${track[@]}" --frames "$pipeline" --out "$work/camera.txt" >"$work/camera.out" 2>"$work/camera.log" ||
  fail "track a GStreamer pipeline: $(tail -3 "$work/camera.log")"
line=$(grep -o 'live feed: .*' "$work/camera.log")
[[ "$line" =~ ^live\ feed:\ 40\ frames\ arrived.*\ ([0-9]+)\ tracked,\ ([0-9]+)\ dropped$ ]] &&
  [ $((BASH_REMATCH[1] + BASH_REMATCH[2])) -eq 40 ] || fail "camera: $line"
awk '!/^#/ { if (n == 0 && $1 != 0 || n && $1 <= last) bad = 1; last = $1; n++ } END { exit bad }' "$work/camera.txt" ||
  fail "camera: timestamps do not start at 0 and increase"

# Ctrl-C two seconds into tracking a 6 s replay: exit 130, the frames tracked written whole.
"$infer" "${track[@]}" --frames "$work/seq.avi" --paced --fps 10 --out "$work/stopped.txt" >"$work/stopped.out" \
  2>"$work/stopped.log" &
interrupt_when_tracking $! 2
rc=$?
[ $rc -eq 130 ] || fail "Ctrl-C on a live feed: exit $rc (want 130): $(tail -2 "$work/stopped.log")"
kept=$(grep -vc '^#' "$work/stopped.txt")
[ "$kept" -gt 1 ] && [ "$kept" -lt 60 ] || fail "Ctrl-C on a live feed kept $kept of 60 frames"
[ "$(($(wc -l <"$work/stopped_frames.csv") - 1))" -eq "$kept" ] || fail "Ctrl-C: frames.csv rows differ from $kept"
[ -s "$work/stopped_mosaic.png" ] || fail "Ctrl-C on a live feed: no mosaic"

expect_error "/dev/video97" "no such camera" -- "$infer" "${track[@]}" --frames /dev/video97 --out "$work/x.txt"
expect_error "camera 97" "cannot open" -- "$infer" "${track[@]}" --frames 97 --out "$work/x.txt"
expect_error "--paced" "camera" -- "$infer" "${track[@]}" --frames 0 --paced --out "$work/x.txt"
expect_error "GStreamer" "appsink" -- "$infer" "${track[@]}" --frames "videotestsrc ! fakesink" --out "$work/x.txt"
expect_error "live feed" "--depth-source gt" -- "$infer" "${track[@]}" --frames "$work/seq.avi" --paced \
  --depth-source gt --gt-depth "$work/seq/depth" --out "$work/x.txt"
expect_error "--fps" "> 0" -- "$infer" "${track[@]}" --frames "$work/seq.avi" --paced --fps 0 --out "$work/x.txt"
head -10 "$work/seq/timestamps.txt" >"$work/short.txt"
expect_error "short.txt" "10 timestamps for more than 10 frames" -- "$infer" "${track[@]}" --frames "$work/seq.avi" \
  --paced --timestamps "$work/short.txt" --out "$work/x.txt"
finish
