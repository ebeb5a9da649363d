#!/usr/bin/env bash
# ddvnb-infer track as a live tool. --igtl against a receiver this project did not write: the OpenIGTLink authors'
# ReceiveServer example (Debian's openigtlink-examples, built as it ships). It must get one TRANSFORM per frame, in
# order, with the trajectory's matrix and the frame's timestamp, and the STRING and IMAGE messages asked for; a
# track with no receiver listening must still finish, say so once, and count what it could not send. On a feed
# paced at its frame rate, Ctrl-C stops the track with what it has done written whole.
set -u
sim=$1
infer=$2
receiver=$3
config=$4
source "$(dirname "$0")/cli_test_lib.sh"

small_sequence "$sim" 30
track=(track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
       --frames "$work/seq/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt")

# The receiver on a free port (it prints "Cannot create a server socket." and exits where the port is taken). It
# reads 100 messages per connection: 30 frames of a transform, a string and an image.
port=""
for try in 1 2 3 4 5 6 7 8; do
  candidate=$((20000 + (RANDOM % 20000)))
  "$receiver" "$candidate" >"$work/rx.out" 2>"$work/rx.err" &
  rx=$!
  sleep 0.3
  if kill -0 "$rx" 2>/dev/null; then port=$candidate; break; fi
done
[ -n "$port" ] || { fail "no port for the receiver: $(cat "$work/rx.err")"; finish; }
"$infer" "${track[@]}" --out "$work/live.txt" --igtl "127.0.0.1:$port" --igtl-status --igtl-frames \
  >"$work/live.out" 2>"$work/live.log" || fail "track --igtl: $(tail -3 "$work/live.log")"
sleep 0.5
kill "$rx" 2>/dev/null
wait "$rx" 2>/dev/null
grep -q "igtl 127.0.0.1:$port: 30 transforms, 30 images, 30 strings sent; 0 dropped; 1 connections, 0 lost" \
  "$work/live.out" || fail "sender summary: $(cat "$work/live.out")"
grep -Eq '^latency: median [0-9.]+ ms, p95 [0-9.]+ ms \(a frame.s arrival to its pose on the socket, 30 frames\)$' \
  "$work/live.out" || fail "latency line: $(cat "$work/live.out")"
head -1 "$work/live_frames.csv" | grep -q ',latency_ms$' || fail "frames.csv lacks latency_ms: $(head -1 "$work/live_frames.csv")"
awk -F, 'NR > 1 && !($NF > 0) {bad = 1} END {exit bad}' "$work/live_frames.csv" ||
  fail "a frame without a positive latency: $(cut -d, -f1,16- "$work/live_frames.csv" | head -5)"
# What the receiver printed, against the trajectory: timestamps (stderr), matrices (stdout, in blocks between
# ===== lines), the strings and the images' dimensions.
python3 - "$work/live.txt" "$work/rx.out" "$work/rx.err" <<'EOF' || fail "the receiver's messages differ from the trajectory"
import math, re, sys
poses = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
blocks = re.findall(r'=+\n(.*?)\n=+', open(sys.argv[2]).read(), re.S)
log = open(sys.argv[3]).read()
kinds = re.findall(r'Time stamp: ([0-9.]+)\nReceiving (\w+) data type', log)
transforms = [float(t) for t, kind in kinds if kind == 'TRANSFORM']
ok = True
def check(cond, what):
    global ok
    if not cond: print('  ' + what); ok = False
check(len(poses) == 30 and len(blocks) == 30 and len(transforms) == 30,
      f'{len(poses)} poses, {len(blocks)} matrices, {len(transforms)} transform timestamps')
check(all(b > a for a, b in zip(transforms, transforms[1:])), 'transform timestamps not increasing (out of order or twice)')
check(sum(1 for _, k in kinds if k == 'STRING') == 30 and sum(1 for _, k in kinds if k == 'IMAGE') == 30,
      'not 30 strings and 30 images')
check(len(re.findall(r'String: branch \d+ trachea, generation 0, [0-9.]+ mm above the carina; (?:confidence [01]\.\d\d|LOST)', log)) == 30, 'status strings')
check(len(re.findall(r'Dimensions\s+: \(64, 64, 1\)', log)) == 30, 'image dimensions')
for pose, block, stamp in zip(poses, blocks, transforms):
    m = [list(map(float, row.split(','))) for row in block.strip().split('\n')]
    t, x, y, z, qx, qy, qz, qw = pose
    r = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
         [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
         [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]
    check(abs(stamp - t) < 1e-6, f'timestamp {stamp} for {t}')
    check(all(abs(m[i][3] - v) < 1e-3 * max(1, abs(v)) for i, v in enumerate((x, y, z))), f'translation at {t}: {m}')
    check(all(abs(m[i][j] - r[i][j]) < 1e-4 for i in range(3) for j in range(3)), f'rotation at {t}: {m}')
    check(m[3] == [0, 0, 0, 1], f'last row at {t}: {m[3]}')
    if not ok: break
sys.exit(0 if ok else 1)
EOF

# No receiver: the track finishes, warns once, and counts the poses it dropped.
"$infer" "${track[@]}" --out "$work/alone.txt" --igtl "127.0.0.1:$port" >"$work/alone.out" 2>"$work/alone.log" ||
  fail "track --igtl without a receiver: $(tail -3 "$work/alone.log")"
[ "$(grep -c "igtl: cannot connect to 127.0.0.1:$port" "$work/alone.log")" -eq 1 ] ||
  fail "not one warning without a receiver: $(grep igtl "$work/alone.log")"
grep -q "igtl 127.0.0.1:$port: 0 transforms, 0 images, 0 strings sent; 30 dropped; 0 connections" "$work/alone.out" ||
  fail "summary without a receiver: $(cat "$work/alone.out")"
[ "$(grep -vc '^#' "$work/alone.txt")" -eq 30 ] || fail "the trajectory without a receiver is not whole"

# Ctrl-C on a feed paced at 5 frames/s (6 s for 30 frames), two seconds into tracking: exit 130, and the trajectory, frames.csv,
# the plot and the markups hold the same frames, more than one and fewer than all.
paced=(track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
       --frames "$work/seq/rgb" --mode e --depth-source gt --gt-depth "$work/seq/depth" --ego-motion-source gt
       --gt-poses "$work/seq/poses.txt" --init-pose "$work/seq/poses.txt" --set tracker.schedule=realtime
       --set tracker.realtime_fps=5)
"$infer" "${paced[@]}" --out "$work/stopped.txt" >"$work/stopped.out" 2>"$work/stopped.log" &
interrupt_when_tracking $! 2
rc=$?
[ $rc -eq 130 ] || fail "Ctrl-C: exit $rc (want 130): $(tail -2 "$work/stopped.log")"
tail -1 "$work/stopped.log" | grep -Eq "^ddvnb-infer: interrupted: .*stopped.txt and the files beside it hold the [0-9]+ frames" ||
  fail "Ctrl-C: last line $(tail -1 "$work/stopped.log")"
kept=$(grep -vc '^#' "$work/stopped.txt")
[ "$kept" -gt 1 ] && [ "$kept" -lt 30 ] || fail "Ctrl-C kept $kept of 30 frames"
[ "$(($(wc -l <"$work/stopped_frames.csv") - 1))" -eq "$kept" ] || fail "frames.csv rows differ from the trajectory's $kept"
[ -s "$work/stopped_plot.png" ] && [ -s "$work/stopped_mosaic.png" ] || fail "Ctrl-C: no plot or mosaic"
[ "$(grep -c '"position"' "$work/stopped_markups.mrk.json")" -eq $((2 * kept)) ] ||
  fail "Ctrl-C: markups do not hold the estimate and the truth of $kept frames"
ls -A "$work" | grep -q '\.tmp' && fail "Ctrl-C left a temporary file: $(ls "$work")"
awk -F, 'NR > 1 && !($NF > 0) {bad = 1} END {exit bad}' "$work/stopped_frames.csv" ||
  fail "paced feed: a frame without a positive latency"

expect_error "--igtl" "HOST:PORT" -- "$infer" "${track[@]}" --out "$work/x.txt" --igtl localhost
expect_error "--igtl" "HOST:PORT" -- "$infer" "${track[@]}" --out "$work/x.txt" --igtl localhost:70000
expect_error "--igtl-device" "1-20" -- "$infer" "${track[@]}" --out "$work/x.txt" --igtl "127.0.0.1:$port" \
  --igtl-device ThisNameIsFarTooLongForIGTL
finish
