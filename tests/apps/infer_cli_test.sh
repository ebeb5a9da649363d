#!/usr/bin/env bash
# ddvnb-infer through its command line: eval on hand-made trajectories, track (registration only, true depth) and
# depth (the shipped lite net) on a small simulated sequence, and bad inputs, each of which must exit 2 with one
# line naming the file and the field.
set -u
config=$3
models=$4
source "$(dirname "$0")/cli_test_lib.sh"
sim=$(bounded "$1")
infer=$(bounded "$2")

# eval: errors 0, 3 and 12 mm -> ATE 5, SR-5 66.7 %, SR-10 66.7 %.
printf '0 0 0 0 0 0 0 1\n1 10 0 0 0 0 0 1\n2 20 0 0 0 0 0 1\n' >"$work/gt.txt"
printf '0 0 0 0 0 0 0 1\n1 13 0 0 0 0 0 1\n2 20 0 12 0 0 0 1\n' >"$work/est.txt"
"$infer" eval --gt "$work/gt.txt" --est "$work/est.txt" --out "$work/eval.json" >"$work/table" 2>/dev/null || fail "eval"
grep -q "5.000 +-" "$work/table" || fail "eval ATE: $(cat "$work/table")"
jq -e '.sr5_percent > 66.666 and .sr5_percent < 66.667' "$work/eval.json" >/dev/null || fail "eval json: $(cat "$work/eval.json")"
# RPE over one frame: 3 mm, then |(7, 0, 12) - (10, 0, 0)| = 12.369 mm -> mean 7.685.
jq -e '.rpe_translation_mean_mm > 7.684 and .rpe_translation_mean_mm < 7.685' "$work/eval.json" >/dev/null || fail "eval rpe: $(cat "$work/eval.json")"
expect_error "rpe_frames" -- "$infer" eval --gt "$work/gt.txt" --est "$work/est.txt" --rpe-frames 0
# plot: a CSV's columns as a PNG; a column the header lacks, a cell that is not a number: one line each.
printf 'series,mm,ate\na,0,1\na,2,3\nb,1,2\n' >"$work/table.csv"
"$infer" plot --csv "$work/table.csv" --x mm --y ate --group series --out "$work/table.png" 2>/dev/null || fail "plot"
[ -s "$work/table.png" ] || fail "plot wrote no png"
expect_error "table.csv" "'rmse'" -- "$infer" plot --csv "$work/table.csv" --x mm --y rmse --out "$work/t2.png"
printf 'mm,ate\n1,oops\n' >"$work/bad.csv"
expect_error "bad.csv" "line 2" "oops" -- "$infer" plot --csv "$work/bad.csv" --x mm --y ate --out "$work/t3.png"
# A gap as long as the trajectory leaves no pair: the RPE is n/a (null), not 0.
"$infer" eval --gt "$work/gt.txt" --est "$work/est.txt" --rpe-frames 3 --out "$work/rpe3.json" >"$work/table" 2>/dev/null ||
  fail "eval --rpe-frames 3"
grep -q "RPE (3 frames) n/a" "$work/table" || fail "eval rpe without pairs: $(cat "$work/table")"
jq -e '.rpe_translation_mean_mm == null and .rpe_pairs == 0' "$work/rpe3.json" >/dev/null || fail "eval rpe json without pairs: $(cat "$work/rpe3.json")"
printf '0.5 0 0 0 0 0 0 1\n' >"$work/late.txt"
expect_error "0.5" "no ground truth" -- "$infer" eval --gt "$work/gt.txt" --est "$work/late.txt"

# A small sequence near the carina.
small_sequence "$sim" 12
# ego-eval: the config's flow over the one whole loop of 10 frames, from the true poses; poses of another count
# than the frames, and a flow option out of range, are one line each.
ego=(ego-eval --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
     --frames "$work/seq/rgb")
"$infer" "${ego[@]}" --gt "$work/seq/poses.txt" --out "$work/ego.json" >"$work/ego.out" 2>/dev/null || fail "ego-eval"
jq -e '.loops == 1' "$work/ego.json" >/dev/null || fail "ego-eval json: $(cat "$work/ego.json")"
grep -q '^ego-motion: 1 loops, error ' "$work/ego.out" || fail "ego-eval summary: $(cat "$work/ego.out")"
grep -v '^#' "$work/seq/poses.txt" | head -5 >"$work/five.txt"
expect_error "12 frames" "five.txt" "5 poses" -- "$infer" "${ego[@]}" --gt "$work/five.txt"
expect_error "presmooth_px" -- "$infer" "${ego[@]}" --gt "$work/seq/poses.txt" --set tracker.flow.presmooth_px=-1
# start-eval: starts anywhere in the upper trachea (ddvnb-sim path --starts), each started from on its own, on the
# true depth and on the depth net's; a range past the carina, and neither depth nor both, are one line each.
"$sim" path --airway "$work/airway" --starts 3 --start-range-mm 10,30 --seed 2 --out "$work/starts.txt" 2>/dev/null ||
  fail "path --starts"
[ "$(grep -vc '^#' "$work/starts.txt")" -eq 3 ] || fail "path --starts wrote not 3 poses: $(cat "$work/starts.txt")"
expect_error "starts" "from 30 to 10" -- "$sim" path --airway "$work/airway" --starts 3 --start-range-mm 30,10 \
  --out "$work/x.txt"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/starts.txt" --camera "$work/camera.yaml" \
  --out "$work/starts" --rgb 2>/dev/null || fail "render the starts"
starts=(start-eval --config "$config" --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
        --frames "$work/starts/rgb" --gt "$work/starts.txt")
"$infer" "${starts[@]}" --set image_size=64 --gt-depth "$work/starts/depth" --out "$work/starts.json" \
  >"$work/starts.out" 2>/dev/null || fail "start-eval --gt-depth"
jq -e '.starts == 3 and (.each | length) == 3' "$work/starts.json" >/dev/null || fail "start-eval json: $(cat "$work/starts.json")"
grep -Eq '^starts: [0-3] of 3 found' "$work/starts.out" || fail "start-eval summary: $(cat "$work/starts.out")"
"$infer" "${starts[@]}" --models "$models" --start-depth-mm -1 >"$work/starts.out" 2>/dev/null ||
  fail "start-eval --models"
grep -Eq '^starts: [0-3] of 3 found' "$work/starts.out" || fail "start-eval summary: $(cat "$work/starts.out")"
expect_error "--models" "--gt-depth" -- "$infer" "${starts[@]}"
track=(track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
       --frames "$work/seq/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth")
"$infer" "${track[@]}" --init-pose "$work/seq/poses.txt" --out "$work/track.txt" >"$work/track.out" 2>"$work/track.log" || fail "track"
# The rate a user gets (decoding and preparing the frames included) beside the tracker's own, in the format
# scripts read; the tracker's line stays the first with a rate in the trajectory's header.
grep -Eq '^tracker: 12 frames in [0-9.e+-]+ s \([0-9.e+-]+ Hz\)' "$work/track.out" &&
  grep -Eq '^end to end: 12 frames in [0-9.e+-]+ s \([0-9.e+-]+ Hz\)$' "$work/track.out" ||
  fail "track's summary lines: $(cat "$work/track.out")"
grep -m1 'Hz)' "$work/track.txt" | grep -q '^# tracker: ' || fail "the trajectory's first rate is not the tracker's"
grep -q '^# end to end: 12 frames' "$work/track.txt" || fail "the trajectory does not record the end-to-end rate"
# The poses beside the frames are the ground truth of a sequence simulated in this airway: summarised against.
grep -q "against $work/seq/poses.txt" "$work/track.log" || fail "track did not summarise against the true poses: $(cat "$work/track.log")"
# A mesh without the simulator's centreline beside it (a CT-derived one) cannot start at the trachea on its own.
mkdir -p "$work/ct" && cp "$work/airway/airway.ply" "$work/ct/"
expect_error "$work/ct/centerline.yaml" "give --init-pose" -- "$infer" track --config "$config" --set image_size=64 \
  --airway "$work/ct/airway.ply" --camera "$work/camera.yaml" --frames "$work/seq/rgb" --mode r --depth-source gt \
  --gt-depth "$work/seq/depth" --out "$work/x.txt"
# Poses of another world (here 1000 mm away, as a CT frame would put them) are not taken for the truth.
mkdir -p "$work/moved" && ln -s "$work/seq/rgb" "$work/moved/rgb"
awk '/^#/ {print; next} {$2 += 1000; print}' "$work/seq/poses.txt" >"$work/moved/poses.txt"
"$infer" track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml" \
  --frames "$work/moved/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt" \
  --out "$work/moved.txt" >/dev/null 2>"$work/moved.log" || fail "track beside poses of another world"
grep -q "moved/poses.txt: not taken as ground truth (12 poses for 12 frames, not all within the airway mesh's bounds)" \
  "$work/moved.log" || fail "poses of another world were taken as ground truth: $(cat "$work/moved.log")"
grep -q "against" "$work/moved.log" && fail "summarised against poses of another world: $(cat "$work/moved.log")"
[ "$(grep -vc '^#' "$work/track.txt")" -eq 12 ] || fail "track wrote not 12 poses"
[ -f "$work/track_frames.csv" ] && [ -f "$work/track_plot.png" ] && [ -f "$work/track_mosaic.png" ] ||
  fail "track csv/plot/mosaic missing"
# Every registered frame records the NCC at its guess and at its optimum, which is never worse (the start is a
# candidate of every registration).
# With the centreline beside the mesh, where the scope is: its branch, generation, lobe, distance from the carina.
[ "$(head -1 "$work/track_frames.csv")" = \
  "timestamp,mode,ncc,guess_ncc,registered,lost,confidence,searched,outside_mm,depth_ms,ego_ms,registration_ms,step_axial_mm,step_lateral_mm,axial_share,axial_gain,branch,generation,lobe,from_carina_mm,latency_ms" ] ||
  fail "track csv header: $(head -1 "$work/track_frames.csv")"
# With a target (a main bronchus, below the trachea the scope goes down), the way there: the remaining distance
# falls as the scope goes on.
"$infer" "${track[@]}" --init-pose "$work/seq/poses.txt" --target 1 --out "$work/nav.txt" >/dev/null 2>&1 ||
  fail "track --target"
head -1 "$work/nav_frames.csv" | grep -q ',from_carina_mm,to_target_mm,next_branch,latency_ms$' || fail "nav csv header: $(head -1 "$work/nav_frames.csv")"
awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "to_target_mm") c = i; next}
          NR == 2 {first = $c} {last = $c; if ($c < 0) bad = 1} END {exit !c || bad || !(last < first)}' \
  "$work/nav_frames.csv" || fail "to_target_mm does not fall: $(cut -d, -f16- "$work/nav_frames.csv" | head -13)"
expect_error "no branch 999" -- "$infer" "${track[@]}" --init-pose "$work/seq/poses.txt" --target 999 --out "$work/nav2.txt"
awk -F, 'NR > 1 && $5 == 1 {n++; if ($4 > $3 + 1e-9 || $4 == 0) bad++} END {exit !(n > 0 && !bad)}' \
  "$work/track_frames.csv" || fail "track csv: guess_ncc missing or above ncc: $(sed -n 1,4p "$work/track_frames.csv")"
# --mode and --m are what ran, and what the recorded config says (the config file has mode er, m 10); --m 0 is
# refused, not taken for "the config's".
grep -q "^  mode: r$" "$work/track_config.yaml" || fail "track_config.yaml does not record --mode r: $(cat "$work/track_config.yaml")"
"$infer" "${track[@]}" --init-pose "$work/seq/poses.txt" --m 4 --out "$work/m4.txt" >/dev/null 2>&1 || fail "track --m 4"
grep -q "^# ddvnb-infer track, mode r, m 4," "$work/m4.txt" || fail "track --m 4 header: $(head -2 "$work/m4.txt")"
grep -q "^  m: 4$" "$work/m4_config.yaml" || fail "m4_config.yaml does not record --m 4: $(cat "$work/m4_config.yaml")"
expect_error "--m" "must be >= 1" -- "$infer" "${track[@]}" --init-pose "$work/seq/poses.txt" --m 0 --out "$work/x.txt"
expect_error "--start-depth-mm" "must be -1 or 0-1000 mm" -- "$infer" "${track[@]}" --start-depth-mm -0.5 --out "$work/x.txt"
"$infer" eval --gt "$work/seq/poses.txt" --est "$work/track.txt" >"$work/table" 2>/dev/null || fail "eval of track"

# The ego-motion loop on the true relative poses and true depth, no nets: the trajectory is the truth's.
"$infer" track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml" \
  --frames "$work/seq/rgb" --mode e --depth-source gt --gt-depth "$work/seq/depth" --ego-motion-source gt \
  --gt-poses "$work/seq/poses.txt" --init-pose "$work/seq/poses.txt" --out "$work/oracle.txt" >/dev/null 2>&1 ||
  fail "track --ego-motion-source gt"
grep -q "^# .*depth gt, ego-motion gt" "$work/oracle.txt" || fail "the trajectory does not say what its sources were"
"$infer" eval --gt "$work/seq/poses.txt" --est "$work/oracle.txt" --out "$work/oracle.json" >/dev/null 2>&1 ||
  fail "eval of the oracle track"
oracle_ate=$(jq -r '.ate_mean_mm' "$work/oracle.json")
awk -v ate="$oracle_ate" 'BEGIN {exit !(ate != "" && ate < 1e-6)}' || fail "oracle track is not the truth: ATE '$oracle_ate' mm"
oracle=(track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
        --frames "$work/seq/rgb" --mode e --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt"
        --out "$work/x.txt" --ego-motion-source gt)
expect_error "gt-poses" -- "$infer" "${oracle[@]}"
head -5 "$work/seq/poses.txt" >"$work/short_poses.txt"
expect_error short_poses.txt "poses but 12 frames" -- "$infer" "${oracle[@]}" --gt-poses "$work/short_poses.txt"

# Flow ego-motion, chosen by the config (the pose net is its fallback, so --models is needed, and the nets' 128 px):
# the trajectory says so, the log reports the flow's inliers; the tracker's new keys are checked by name.
flow=(track --config "$config" --airway "$work/airway/airway.ply" --camera "$work/camera.yaml"
      --frames "$work/seq/rgb" --mode e --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt"
      --models "$models")
"$infer" "${flow[@]}" --set tracker.ego_motion=flow --set tracker.ego_reference_depth=model \
  --set tracker.axial_correction=0 --out "$work/flow.txt" >/dev/null 2>"$work/flow.log" ||
  fail "track with tracker.ego_motion flow: $(cat "$work/flow.log")"
grep -q "^# .*depth gt, ego-motion flow" "$work/flow.txt" || fail "the flow track does not say so: $(head -2 "$work/flow.txt")"
grep -q "flow ego-motion: 11 estimates" "$work/flow.log" || fail "no flow report: $(cat "$work/flow.log")"
expect_error "tracker.ego_motion" "must be net or flow" -- "$infer" "${flow[@]}" --set tracker.ego_motion=gt \
  --out "$work/x.txt"
expect_error "ego_reference_depth" "must be estimate or model" -- "$infer" "${oracle[@]}" --gt-poses "$work/seq/poses.txt" \
  --set tracker.ego_reference_depth=truth
expect_error "axial_correction" "must be in [0, 1]" -- "$infer" "${oracle[@]}" --gt-poses "$work/seq/poses.txt" \
  --set tracker.axial_correction=2
expect_error "axial_sharpness" "must be >= 0" -- "$infer" "${oracle[@]}" --gt-poses "$work/seq/poses.txt" \
  --set tracker.axial_sharpness=-0.1
expect_error "max_depth_mm" "must be > 0" -- "$infer" "${oracle[@]}" --gt-poses "$work/seq/poses.txt" \
  --set tracker.flow.max_depth_mm=0

# depth-eval: the truth against itself is perfect; against a copy with one map removed it is an error.
"$infer" depth-eval --gt "$work/seq/depth" --est "$work/seq/depth" --config "$config" --out "$work/depth.json" >"$work/table" 2>/dev/null ||
  fail "depth-eval"
jq -e '.mae_mm == 0' "$work/depth.json" >/dev/null || fail "depth-eval json: $(cat "$work/depth.json")"
# The breakdown by true depth: every range the edges ask for, each with est / true = 1 against itself.
"$infer" depth-eval --gt "$work/seq/depth" --est "$work/seq/depth" --range-edges 0 20 1000 --out "$work/ranges.json" \
  >/dev/null 2>&1 || fail "depth-eval --range-edges"
jq -e '(.by_true_depth | length) == 2 and all(.by_true_depth[]; .est_over_true == 1)' "$work/ranges.json" >/dev/null || fail "depth-eval ranges: $(cat "$work/ranges.json")"
expect_error "must increase" -- "$infer" depth-eval --gt "$work/seq/depth" --est "$work/seq/depth" --range-edges 0 40 20
# Only pixels inside the scope's image are scored: with a mask that shows nothing (the camera.yaml beside the
# truth, or --camera), no frame has a pixel to score.
width=$(sed -n 's/^width: //p' "$work/seq/camera.yaml"); height=$(sed -n 's/^height: //p' "$work/seq/camera.yaml")
mkdir -p "$work/masked" && cp -r "$work/seq/depth" "$work/masked/" &&
  { cat "$work/seq/camera.yaml"; echo "mask: blind.pgm"; } >"$work/masked/camera.yaml" &&
  { printf 'P5\n%s %s\n255\n' "$width" "$height"; head -c $((width * height)) /dev/zero; } >"$work/masked/blind.pgm"
expect_error "none of the 12 frames" -- "$infer" depth-eval --gt "$work/masked/depth" --est "$work/seq/depth"
expect_error "none of the 12 frames" -- "$infer" depth-eval --gt "$work/seq/depth" --est "$work/seq/depth" \
  --camera "$work/masked/camera.yaml"
mkdir -p "$work/fewer" && cp "$work/seq/depth/000000.png" "$work/fewer/"
expect_error fewer "1 depth maps" -- "$infer" depth-eval --gt "$work/seq/depth" --est "$work/fewer"

# depth with a models folder: one map per frame at the net's size, camera.yaml beside the frames found.
"$infer" depth --models "$models" --frames "$work/seq/rgb" --out "$work/est_depth" >/dev/null 2>&1 || fail "depth --models"
[ "$(ls "$work/est_depth"/[0-9]*.png | wc -l)" -eq 12 ] || fail "depth wrote not 12 maps"
[ -s "$work/est_depth/mosaic.png" ] || fail "depth wrote no mosaic.png"
# Again on fewer frames into the same folder: its maps are those frames', none of the first run's is left.
mkdir -p "$work/three_frames" && cp "$work/seq/rgb/00000"[0-2].png "$work/seq/camera.yaml" "$work/three_frames/"
"$infer" depth --models "$models" --frames "$work/three_frames" --out "$work/est_depth" >/dev/null 2>&1 ||
  fail "depth --models again"
[ "$(ls "$work/est_depth"/[0-9]*.png | wc -l)" -eq 3 ] || fail "a second depth run left the first one's maps"
"$infer" depth --models "$models" --frames "$work/seq/rgb" --out "$work/est_depth" >/dev/null 2>&1 ||
  fail "depth --models a third time"
"$infer" depth-eval --gt "$work/seq/depth" --est "$work/est_depth" --config "$models/depth.yaml" \
  --out "$work/net_depth.json" >/dev/null 2>&1 || fail "depth-eval of the net's maps"
[ -s "$work/net_depth_mosaic.png" ] || fail "depth-eval --out wrote no mosaic beside the report"
expect_error "either --models" -- "$infer" depth --models "$models" --model "$models/g_depth.pt" --frames "$work/seq/rgb" --out "$work/x"
mkdir -p "$work/no_models"
expect_error depth.yaml -- "$infer" depth --models "$work/no_models" --frames "$work/seq/rgb" --out "$work/x"
expect_error "--frames" "$work/absent" -- "$infer" depth --models "$models" --frames "$work/absent" --out "$work/x"
mkdir -p "$work/videos" && : >"$work/videos/clip.avi"
expect_error clip.avi "--camera" -- "$infer" depth --models "$models" --frames "$work/videos/clip.avi" --out "$work/x"
expect_error clip.avi "cannot open" -- "$infer" depth --models "$models" --frames "$work/videos/clip.avi" \
  --camera "$work/camera.yaml" --out "$work/x"
# A damaged MP4 (a recording cut short, its index lost): FFmpeg's complaint goes into the one line, not beside it.
"$sim" video --frames "$work/seq/rgb" --out "$work/videos/whole.mp4" >/dev/null 2>&1 || fail "video"
head -c 3000 "$work/videos/whole.mp4" >"$work/videos/bad.mp4"
expect_error bad.mp4 "cannot open as a video" -- "$infer" depth --models "$models" --frames "$work/videos/bad.mp4" \
  --camera "$work/camera.yaml" --out "$work/x"
# Bytes GStreamer's type finder takes for LRC subtitles ('[' and 500 more): a reader that asks GStreamer after FFmpeg
# waits there for a video stream without end (2 of 800 files of 3000 random bytes did so).
{ printf '['; printf 'x%.0s' $(seq 500); } >"$work/videos/lyrics.mp4"
expect_error lyrics.mp4 "cannot open as a video" -- "$infer" depth --models "$models" \
  --frames "$work/videos/lyrics.mp4" --camera "$work/camera.yaml" --out "$work/x"

# Bad inputs.
printf '# nothing\n' >"$work/empty.txt"
expect_error empty.txt "no poses" -- "$infer" "${track[@]}" --init-pose "$work/empty.txt" --out "$work/x.txt"
printf 'solid x\nendsolid x\n' >"$work/bad.stl"
expect_error bad.stl -- "$infer" track --config "$config" --airway "$work/bad.stl" --camera "$work/camera.yaml" \
  --frames "$work/seq/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt" --out "$work/x.txt"
printf 'width: 80\nheight: 64\nfx: 26.1\nfy: 26.1\ncx: 39.5\ncy: 31.5\n' >"$work/wide.yaml"
expect_error 000000.png "64x64" "80x64" -- "$infer" track --config "$config" --airway "$work/airway/airway.ply" --camera "$work/wide.yaml" \
  --frames "$work/seq/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt" --out "$work/x.txt"
mkdir -p "$work/gap"
cp "$work/seq/depth/000000.png" "$work/gap/000000.png"; cp "$work/seq/depth/000002.png" "$work/gap/000002.png"
expect_error gap 000001.png -- "$infer" "${track[@]/$work\/seq\/depth/$work/gap}" --init-pose "$work/seq/poses.txt" --out "$work/x.txt"
expect_error models -- "$infer" track --config "$config" --airway "$work/airway/airway.ply" --camera "$work/camera.yaml" \
  --frames "$work/seq/rgb" --init-pose "$work/seq/poses.txt" --out "$work/x.txt"

# An output is never an input, never replaces one and never lies inside a folder the command reads.
cp "$work/gt.txt" "$work/gt_copy.txt"
expect_error "--out" "--gt" "overwrite" -- "$infer" eval --gt "$work/gt.txt" --est "$work/est.txt" --out "$work/gt.txt"
cmp -s "$work/gt.txt" "$work/gt_copy.txt" || fail "eval --out overwrote --gt"
cp "$work/seq/poses.txt" "$work/init.txt" && cp "$work/init.txt" "$work/init_copy.txt"
expect_error "--init-pose" "overwrite" -- "$infer" "${track[@]}" --init-pose "$work/init.txt" --out "$work/init.txt"
cmp -s "$work/init.txt" "$work/init_copy.txt" || fail "track --out overwrote --init-pose"
expect_error "--frames" "inside a folder" -- "$infer" "${track[@]}" --init-pose "$work/init.txt" \
  --out "$work/seq/rgb/track.txt"
expect_error "the poses.txt beside --frames" -- "$infer" "${track[@]}" --init-pose "$work/init.txt" \
  --out "$work/seq/poses.txt"
expect_error "--gt" "inside a folder" -- "$infer" depth-eval --gt "$work/seq/depth" --est "$work/seq/depth" \
  --out "$work/seq/depth/report.json"
[ ! -e "$work/seq/depth/report.json" ] && [ ! -e "$work/seq/depth/report_mosaic.png" ] || fail "depth-eval wrote into --gt"
# A folder holding a config.yaml and a user's file is no depth output: before the marker it was replaced whole.
mkdir -p "$work/paper" && echo "a: 1" >"$work/paper/config.yaml" && echo '\\section{}' >"$work/paper/paper.tex"
expect_error paper ".ddvnb-output" -- "$infer" depth --models "$models" --frames "$work/seq/rgb" --out "$work/paper"
[ -f "$work/paper/paper.tex" ] || fail "depth deleted a user's folder"
expect_error "--frames" "inside the output folder" -- "$infer" depth --models "$models" --frames "$work/seq/rgb" \
  --out "$work/seq"
# A text file is no video (FFmpeg's tty decoder "decoded" one and it was tracked, exit 0).
echo "a study's notes" >"$work/notes.txt"
expect_error notes.txt "not a frames folder nor a video" -- "$infer" track --config "$config" --models "$models" \
  --airway "$work/airway/airway.ply" --camera "$work/camera.yaml" --frames "$work/notes.txt" \
  --init-pose "$work/init.txt" --out "$work/x.txt"
# Poses out of time order, and NaN in a config, are refused whichever key or flag they come through.
tac "$work/seq/poses.txt" | grep -v '^#' >"$work/reversed.txt"
expect_error reversed.txt "timestamps must increase" -- "$infer" "${oracle[@]}" --gt-poses "$work/reversed.txt"
expect_error "tracker.lost_ncc" "a finite number" -- "$infer" "${track[@]}" --init-pose "$work/init.txt" \
  --set tracker.lost_ncc=.nan --out "$work/x.txt"
finish
