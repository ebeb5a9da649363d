#!/usr/bin/env bash
# ddvnb-sim end to end through its command line: airway -> path -> render on a small tree, then bad inputs,
# each of which must exit 2 with one line on stderr naming the file and the field.
set -u
source "$(dirname "$0")/cli_test_lib.sh"
sim=$(bounded "$1")

cat >"$work/sim.yaml" <<YAML
dataset: {cases: 1, sequences_per_case: 1, seed: 1, camera: $work/camera.yaml}
airway: {max_generation: 3}
mesher: {voxel_mm: 1.5}
path: {frames: 5}
YAML
printf 'width: 32\nheight: 32\nfx: 13\nfy: 13\ncx: 15.5\ncy: 15.5\n' >"$work/camera.yaml"

# The happy path.
"$sim" airway --seed 3 --config "$work/sim.yaml" --out "$work/airway" 2>/dev/null || fail "airway"
"$sim" path --airway "$work/airway" --out "$work/poses.txt" --frames 5 --seed 2 2>/dev/null || fail "path"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/poses.txt" --camera "$work/camera.yaml" \
  --out "$work/seq" --rgb 2>/dev/null || fail "render"
for f in seq/rgb/000004.png seq/depth/000004.png seq/poses.txt seq/timestamps.txt seq/camera.yaml airway/centerline.yaml; do
  [ -f "$work/$f" ] || fail "missing $f"
done
[ "$(grep -vc '^#' "$work/poses.txt")" -eq 5 ] || fail "path has not 5 poses"
# Rendered again with fewer poses into the same folder: none of the first render's frames is left; a folder that
# is not a sequence is refused and kept.
grep -v '^#' "$work/poses.txt" | head -3 >"$work/three.txt"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" \
  --out "$work/seq" --rgb 2>/dev/null || fail "render again"
[ "$(ls "$work/seq/rgb" | wc -l)" -eq 3 ] && [ "$(ls "$work/seq/depth" | wc -l)" -eq 3 ] ||
  fail "a second render left the first one's frames: $(ls "$work/seq/rgb")"
# A camera with a lens is rendered through it, with both backends, and the sequence's camera.yaml keeps the lens.
printf 'width: 64\nheight: 64\nfx: 40\nfy: 40\ncx: 31.5\ncy: 31.5\ndistortion_model: fisheye\nk1: -0.01\n' >"$work/fisheye.yaml"
for backend in raycast osmesa; do
  "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/fisheye.yaml" --rgb \
    --backend $backend --out "$work/fisheye_$backend" 2>/dev/null || fail "render through a fisheye ($backend)"
  grep -q "distortion_model: fisheye" "$work/fisheye_$backend/camera.yaml" || fail "the $backend render lost the lens"
  [ "$(ls "$work/fisheye_$backend/rgb" | wc -l)" -eq 3 ] || fail "the $backend fisheye render is not 3 frames"
done
# CT-to-body mismatch: the frames are the body's, poses.txt stays the truth on the model, poses_body.txt beside it.
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" --rgb \
  --static-rms 2 --breathing 6 --seed 4 --out "$work/body" 2>/dev/null || fail "render with a mismatch"
cmp -s "$work/body/poses.txt" "$work/fisheye_raycast/poses.txt" || fail "a mismatch changed the truth (poses.txt)"
[ "$(grep -vc '^#' "$work/body/poses_body.txt")" -eq 3 ] || fail "poses_body.txt has not 3 poses"
cmp -s "$work/body/poses_body.txt" "$work/body/poses.txt" && fail "poses_body.txt is the model's poses"
[ -f "$work/fisheye_raycast/poses_body.txt" ] && fail "a rigid render wrote poses_body.txt"
expect_error "--breathing" "[0, 50]" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --breathing -1 --out "$work/x"
expect_error "--breathing-period" "nan" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --breathing 3 --breathing-period nan --out "$work/x"
expect_error "breathing" "raycast" "osmesa" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --breathing 5 --backend osmesa --out "$work/x"
expect_error "nowhere.yaml" "centreline" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --static-rms 2 --centerline "$work/nowhere.yaml" --out "$work/x"
# A sequence's frames as a video (what a bronchoscope's recorder gives the tracker); bad input named.
"$sim" video --frames "$work/seq/rgb" --out "$work/seq.mp4" 2>/dev/null || fail "video"
[ -s "$work/seq.mp4" ] || fail "video wrote no $work/seq.mp4"
expect_error "seq.avi" "codec" -- "$sim" video --frames "$work/seq/rgb" --out "$work/seq.avi" --codec XVID
expect_error "seq.txt" "video" -- "$sim" video --frames "$work/seq/rgb" --out "$work/seq.txt"
# Flat normals change the shading only.
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" --rgb \
  --flat-normals --out "$work/flat" 2>/dev/null || fail "render with flat normals"
cmp -s "$work/flat/rgb/000002.png" "$work/seq/rgb/000002.png" && fail "flat normals shaded as smooth ones"
cmp -s "$work/flat/depth/000002.png" "$work/seq/depth/000002.png" || fail "flat normals changed the depth"
# A scope mask: black beyond the rim, the mask beside the frames and named in camera.yaml, which a render with that
# camera takes up again (its own mask); the depth is the whole frame's. Both at once are refused.
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" --rgb \
  --scope-mask octagon --scope-mask-radius 0.9 --out "$work/masked" 2>/dev/null || fail "render with a scope mask"
grep -q "^mask: mask.png" "$work/masked/camera.yaml" || fail "the masked render's camera.yaml names no mask.png"
[ -f "$work/masked/mask.png" ] || fail "the masked render wrote no mask.png"
cmp -s "$work/masked/depth/000002.png" "$work/seq/depth/000002.png" || fail "the scope mask changed the depth"
cmp -s "$work/masked/rgb/000002.png" "$work/seq/rgb/000002.png" && fail "the scope mask left the frame as it was"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/masked/camera.yaml" --rgb \
  --out "$work/masked_again" 2>/dev/null || fail "render with a camera that names its mask"
cmp -s "$work/masked_again/rgb/000002.png" "$work/masked/rgb/000002.png" || fail "the camera's own mask was not drawn"
expect_error "--scope-mask" "names its own mask" -- "$sim" render --mesh "$work/airway/airway.ply" \
  --poses "$work/three.txt" --camera "$work/masked/camera.yaml" --scope-mask round --out "$work/x"
expect_error "--scope-mask" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --scope-mask oval --out "$work/x"
printf 'width: 16\nheight: 16\nfx: 7\nfy: 7\ncx: 7.5\ncy: 7.5\nmask: masked/mask.png\n' >"$work/wrong_mask.yaml"
expect_error "mask.png" "32x32" "wrong_mask.yaml" "16x16" -- "$sim" render --mesh "$work/airway/airway.ply" \
  --poses "$work/three.txt" --camera "$work/wrong_mask.yaml" --rgb --out "$work/x"
# Artefacts: the frames differ from the clean render's, the depth does not; artefacts.csv has a row per frame.
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" --rgb \
  --artefacts --occlusion-rate 1 --out "$work/artefacts" 2>/dev/null || fail "render with artefacts"
[ "$(tail -n +2 "$work/artefacts/artefacts.csv" | wc -l)" -eq 3 ] || fail "artefacts.csv has not 3 rows"
awk -F, 'NR > 1 && $2 == 0 { bad = 1 } END { exit bad }' "$work/artefacts/artefacts.csv" ||
  fail "an occlusion rate of 1 left a frame clear: $(cat "$work/artefacts/artefacts.csv")"
cmp -s "$work/artefacts/rgb/000002.png" "$work/seq/rgb/000002.png" && fail "artefacts left the frame as it was"
cmp -s "$work/artefacts/depth/000002.png" "$work/seq/depth/000002.png" || fail "artefacts changed the depth"
expect_error "--rgb" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --artefacts --out "$work/x"
expect_error "--occlusion-rate" "[0, 1]" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --rgb --occlusion-rate 2 --out "$work/x"
# A lens that sees near 90 deg off its axis is beyond what a pinhole render reaches: osmesa says so.
printf 'width: 64\nheight: 64\nfx: 20\nfy: 20\ncx: 31.5\ncy: 31.5\ndistortion_model: fisheye\n' >"$work/wide.yaml"
expect_error "osmesa" "deg off its axis" "raycast" -- "$sim" render --mesh "$work/airway/airway.ply" \
  --poses "$work/three.txt" --camera "$work/wide.yaml" --backend osmesa --out "$work/wide_seq"
mkdir -p "$work/notes" && echo keep >"$work/notes/todo.txt"
expect_error notes ".ddvnb-output" "never deleted" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --out "$work/notes"
[ -f "$work/notes/todo.txt" ] || fail "render deleted a folder that was not its output"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/poses.txt" --camera "$work/camera.yaml" \
  --out "$work/seq" --rgb 2>/dev/null || fail "render a third time"
# A user's study folder that holds a poses.txt is no render output: before the marker it was replaced whole.
mkdir -p "$work/study" && cp "$work/poses.txt" "$work/study/poses.txt" && echo video >"$work/study/video.mp4" &&
  echo notes >"$work/study/README"
expect_error study ".ddvnb-output" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --out "$work/study"
[ -f "$work/study/video.mp4" ] && [ -f "$work/study/README" ] || fail "render deleted a study folder's files"
# Nor may an output folder hold the command's own input (--out the folder of --poses), even its own earlier output.
expect_error "--poses" "inside the output folder" -- "$sim" render --mesh "$work/airway/airway.ply" \
  --poses "$work/seq/poses.txt" --camera "$work/camera.yaml" --out "$work/seq"
[ -f "$work/seq/poses.txt" ] || fail "render deleted its own input"
# A finished output a user added a file to is refused, naming the file.
echo mine >"$work/seq/notes.tex"
expect_error seq "notes.tex" "did not write" -- "$sim" render --mesh "$work/airway/airway.ply" \
  --poses "$work/three.txt" --camera "$work/camera.yaml" --out "$work/seq"
rm "$work/seq/notes.tex"
# A killed run's temporary of this output goes with the next run; another output's stays.
mkdir -p "$work/.seq.tmp999999999/rgb" "$work/.other.tmp999999999"
"$sim" render --mesh "$work/airway/airway.ply" --poses "$work/three.txt" --camera "$work/camera.yaml" \
  --out "$work/seq" 2>/dev/null || fail "render over its own output"
[ ! -e "$work/.seq.tmp999999999" ] && [ -d "$work/.other.tmp999999999" ] ||
  fail "render did not remove its own stale temporary alone"
# A path may be written beside the airway it reads, never over it.
"$sim" path --airway "$work/airway" --out "$work/airway/poses.txt" --frames 5 2>/dev/null || fail "path beside its airway"
expect_error "--airway's centerline.yaml" "overwrite" -- "$sim" path --airway "$work/airway" \
  --out "$work/airway/centerline.yaml" --frames 5
expect_error "frames" "1000000" -- "$sim" path --airway "$work/airway" --out "$work/long.txt" --frames 100000000
# A PLY header that declares far more than the file holds is refused at once (it hung assimp's reader).
{ printf 'ply\nformat ascii 1.0\nelement vertex 50000000\nproperty float x\nproperty float y\nproperty float z\n'
  printf 'element face 100000000\nproperty list uchar int vertex_indices\nend_header\n'
  for i in 1 2 3 4 5 6 7 8 9 10; do echo "0 0 0"; done; } >"$work/lies.ply"
expect_error lies.ply "too little data" -- timeout 20 "$sim" render --mesh "$work/lies.ply" --poses "$work/three.txt" \
  --camera "$work/camera.yaml" --out "$work/lies"
# A YAML alias bomb of under 1 KB is refused at once (it hung every command that reads YAML).
{ echo 'a: &a [x, x, x, x, x, x, x, x, x]'
  for l in b c d e f g h i; do p=$(echo "$l" | tr 'b-i' 'a-h'); echo "$l: &$l [*$p, *$p, *$p, *$p, *$p, *$p, *$p, *$p, *$p]"; done
} >"$work/bomb.yaml"
expect_error bomb.yaml aliases -- timeout 20 "$sim" dataset --config "$work/bomb.yaml" --print-config
expect_error "--set path.frames=" "no value" -- "$sim" dataset --config "$work/sim.yaml" --set path.frames= --print-config
# A dataset records the version --version prints (what the scripts compare before they reuse one).
"$sim" dataset --config "$work/sim.yaml" --out "$work/data" 2>/dev/null || fail "dataset"
# Shards of it (the config's 1 case: shard 1/2 writes none), merged, are the same files.
for i in 0 1; do
  "$sim" dataset --config "$work/sim.yaml" --shard "$i/2" --out "$work/shard$i" 2>/dev/null || fail "dataset --shard $i/2"
done
"$sim" dataset --merge "$work/shard1" "$work/shard0" --out "$work/merged" 2>/dev/null || fail "dataset --merge"
diff -r "$work/data" "$work/merged" >/dev/null || fail "the merged shards differ from the dataset written whole"
expect_error "--shard" "I/N" -- "$sim" dataset --config "$work/sim.yaml" --shard 2/2 --out "$work/x"
expect_error "shard 1/2 is missing" -- "$sim" dataset --merge "$work/shard0" --out "$work/x"
expect_error "not a shard" -- "$sim" dataset --merge "$work/data" "$work/shard1" --out "$work/x"
expect_error "--config is required" -- "$sim" dataset --out "$work/x"
version=$("$sim" --version) || fail "--version"
[ -n "$version" ] && grep -qxF "generator_version: $version" "$work/data/dataset.yaml" ||
  fail "--version '$version' is not the dataset's generator_version"
# --print-config prints the config.yaml a dataset of the same arguments records (what reproduce.sh compares),
# and simulates nothing.
"$sim" dataset --config "$work/sim.yaml" --print-config >"$work/printed.yaml" 2>/dev/null || fail "--print-config"
cmp -s "$work/printed.yaml" "$work/data/config.yaml" || fail "--print-config is not the dataset's config.yaml"
"$sim" dataset --config "$work/sim.yaml" --set path.frames=6 --print-config >"$work/printed.yaml" 2>/dev/null &&
  ! cmp -s "$work/printed.yaml" "$work/data/config.yaml" || fail "--print-config does not follow --set"
# scripts/datasets.sh's simulated_with, on it: a dataset is kept only for the arguments that simulated it.
source "$(dirname "$0")/../../scripts/datasets.sh"
simulated_with "$sim" "$work/data" --config "$work/sim.yaml" || fail "simulated_with: not its own arguments' dataset"
! simulated_with "$sim" "$work/data" --config "$work/sim.yaml" --set dataset.first_sequence=1 2>/dev/null ||
  fail "simulated_with: a dataset of other arguments"
! simulated_with "$sim" "$work/airway" --config "$work/sim.yaml" 2>/dev/null || fail "simulated_with: not a dataset"
# dataset_mismatch, what the scripts refuse trained-on data by: silent for its own arguments, for any arguments
# of this version when none are given, and for no dataset; a line for other arguments and for another version.
[ -z "$(dataset_mismatch "$sim" "$work/data" --config "$work/sim.yaml")" ] &&
  [ -z "$(dataset_mismatch "$sim" "$work/data")" ] && [ -z "$(dataset_mismatch "$sim" "$work/none" --config "$work/sim.yaml")" ] ||
  fail "dataset_mismatch: a dataset of these arguments, or none, is no mismatch"
dataset_mismatch "$sim" "$work/data" --config "$work/sim.yaml" --set path.frames=6 | grep -q "$work/data .*other arguments" ||
  fail "dataset_mismatch: says nothing of a dataset of other arguments"
cp -r "$work/data" "$work/old_data" && sed -i 's/^generator_version: .*/generator_version: 0-old/' "$work/old_data/dataset.yaml"
dataset_mismatch "$sim" "$work/old_data" --config "$work/sim.yaml" | grep -q "$work/old_data was simulated by '0-old'" &&
  dataset_mismatch "$sim" "$work/old_data" | grep -q "0-old" || fail "dataset_mismatch: says nothing of another version"
# simulate_dataset keeps a dataset of its arguments and simulates one of other arguments again.
touch "$work/data/kept"
simulate_dataset "$sim" "$work/data" --config "$work/sim.yaml" 2>/dev/null && [ -f "$work/data/kept" ] ||
  fail "simulate_dataset: did not keep the dataset of its arguments"
simulate_dataset "$sim" "$work/data" --config "$work/sim.yaml" --set path.frames=6 2>/dev/null &&
  [ ! -f "$work/data/kept" ] && [ -f "$work/data/case_000/seq_000/rgb/000005.png" ] ||
  fail "simulate_dataset: did not simulate a dataset of other arguments again"

# A CT-like surface of the airway, in a scanner's frame, imported without its centreline: the four files, the CSV's
# header, and every point in the scanner's frame (the model's x and y turned, 500 mm off).
"$sim" ct-surface --airway "$work/airway" --out "$work/ct.stl" --voxel 1 --ras --offset 0,0,-500 2>/dev/null || fail "ct-surface"
"$sim" airway --mesh "$work/ct.stl" --out "$work/imported" 2>"$work/import.log" || fail "airway --mesh: $(cat "$work/import.log")"
for f in airway.ply centerline.yaml centerline.csv centerline.png; do [ -s "$work/imported/$f" ] || fail "import: no $f"; done
[ "$(head -1 "$work/imported/centerline.csv")" = "branch,parent,generation,lobe,x,y,z,radius" ] || fail "centerline.csv header"
awk -F, 'NR > 1 && ($7 > -500 || $7 < -700) { bad = 1 } END { exit bad }' "$work/imported/centerline.csv" ||
  fail "centerline.csv points are not in the scanner's frame"
grep -q "lobes \[RMB LMB" "$work/import.log" || fail "import: main bronchi not labelled: $(cat "$work/import.log")"
# Against the generator's own centreline, in the same scanner frame: the same branches, lobes as the generator's.
"$sim" centerline-eval --truth "$work/airway/centerline.yaml" --est "$work/imported/centerline.yaml" --ras \
  --offset 0,0,-500 >"$work/accuracy.txt" 2>/dev/null || fail "centerline-eval"
grep -q "(the same); 0 lobe mismatches" "$work/accuracy.txt" || fail "centerline-eval: $(cat "$work/accuracy.txt")"
"$sim" centerline-eval --truth "$work/airway/centerline.yaml" --est "$work/imported/centerline.yaml" \
  >"$work/accuracy.txt" 2>/dev/null && grep -q "^centerline accuracy: 0 % of" "$work/accuracy.txt" ||
  fail "centerline-eval in the wrong frame: $(cat "$work/accuracy.txt")"
"$sim" path --airway "$work/imported" --out "$work/imported_poses.txt" --frames 5 2>/dev/null || fail "path on an import"
# --target-point: the branch nearest to it is the first target (here the point at the end of branch 2's axis).
point=$(awk -F, '$1 == 2 {p = $5 "," $6 "," $7} END {print p}' "$work/imported/centerline.csv")
"$sim" path --airway "$work/imported" --out "$work/to_point.txt" --target-point "$point" 2>/dev/null &&
  grep -q "targets 2," "$work/to_point.txt" || fail "path --target-point $point: $(grep targets "$work/to_point.txt")"
# A dataset of the patient's own airway: one case copied from the imported folder, one imported from the STL.
cat >"$work/patient.yaml" <<YAML
dataset: {sequences_per_case: 1, seed: 1, camera: $work/camera.yaml, airways: [imported, ct.stl]}
path: {frames: 3}
YAML
"$sim" dataset --config "$work/patient.yaml" --out "$work/patient" 2>"$work/patient.log" || fail "dataset of airways: $(tail -1 "$work/patient.log")"
cmp -s "$work/patient/case_000/centerline.yaml" "$work/imported/centerline.yaml" &&
  cmp -s "$work/patient/case_001/centerline.yaml" "$work/imported/centerline.yaml" &&
  [ -f "$work/patient/case_001/seq_000/depth/000002.png" ] || fail "dataset of airways: not the imported airway's cases"
sed 's/airways: \[imported, ct.stl\]/airways: [imported, none.stl]/' "$work/patient.yaml" >"$work/missing.yaml"
expect_error missing.yaml "dataset.airways" "none.stl" -- "$sim" dataset --config "$work/missing.yaml" --print-config
echo "solid nothing" >"$work/text.stl"
expect_error text.stl -- "$sim" airway --mesh "$work/text.stl" --out "$work/i1"
printf 'v 0 0 0\nv 0.02 0 0\nv 0 0.02 0\nv 0 0 0.02\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >"$work/metres.obj"
expect_error metres.obj "millimetres" -- "$sim" airway --mesh "$work/metres.obj" --out "$work/i2"
printf 'v 0 0 0\nv 40 0 0\nv 0 40 0\nv 40 40 0\nv 0 0 40\nv 40 0 40\nv 0 40 40\nv 40 40 40\n' >"$work/box.obj"
printf 'f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n' >>"$work/box.obj"
expect_error box.obj "no airway-like tube" -- "$sim" airway --mesh "$work/box.obj" --out "$work/i3"
printf 'v 0 0 0\nv 900 0 0\nv 0 900 0\nv 0 0 900\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >"$work/huge.obj"
expect_error huge.obj "too large" "centerline.voxel_mm" -- "$sim" airway --mesh "$work/huge.obj" --out "$work/i5"
expect_error ct.stl "trachea point" -- "$sim" airway --mesh "$work/ct.stl" --trachea-point 0,0,0 --out "$work/i4"

# Bad inputs.
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n' >"$work/no_faces.ply"
expect_error no_faces.ply -- "$sim" render --mesh "$work/no_faces.ply" --poses "$work/poses.txt" --camera "$work/camera.yaml" --out "$work/x"
printf 'x1,y1,z1,x2,y2,radius\n0,0,0,0,0,1\n' >"$work/branches.csv"
expect_error branches.csv "'z2'" -- "$sim" airway --branches "$work/branches.csv" --out "$work/y"
sed '2s/.*/0.03 1 2 nan 0 0 0 1/' "$work/poses.txt" >"$work/nan.txt"
expect_error nan.txt "tz" "not finite" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/nan.txt" --camera "$work/camera.yaml" --out "$work/z"
printf 'width: 32\nheight: 32\nfy: 13\ncx: 15.5\ncy: 15.5\n' >"$work/no_fx.yaml"
expect_error no_fx.yaml "'fx'" -- "$sim" render --mesh "$work/airway/airway.ply" --poses "$work/poses.txt" --camera "$work/no_fx.yaml" --out "$work/w"
expect_error sim.yaml "mesher.voxl_mm" -- "$sim" airway --seed 1 --config "$work/sim.yaml" --set mesher.voxl_mm=2 --out "$work/v"
expect_error sim.yaml "dataset.first_sequence" -- "$sim" dataset --config "$work/sim.yaml" --set dataset.first_sequence=-2 --print-config
expect_error "--out" -- "$sim" dataset --config "$work/sim.yaml"
expect_error centerline.yaml -- "$sim" path --airway "$work" --out "$work/p.txt"

finish
