#!/usr/bin/env bash
# Trains the shipped lite weights from simulated data and copies them, with their configs and logs, to
# weights/lite/ (what scripts/demo.sh and the tracker load). Every step resumes: run it again after an interruption.
#   scripts/train-lite.sh [WORK_DIR]        (default out/train-lite; ~45 min on 2 CPU cores)
# Steps: 6 patient-style airways, one whole bronchoscopy each (into both lungs and back out, ~3000 frames) at
# 128x128 (RGB + depth; the last airway is the pose net's held-out validation), an unseen airway for the depth
# net's validation RMSE, 3 unseen airways to choose its epoch on (scripts/datasets.sh), the ego-motion net, the
# depth net (every epoch kept), the epoch that tracks the 3 airways' whole procedures best with F+R
# (scripts/choose-epoch.sh, ~10 min).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-out/train-lite}
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
sim="$build/sim/ddvnb-sim"
train="$build/train/ddvnb-train"
source scripts/datasets.sh
mkdir -p "$work"

train_args="--config configs/sim/patient.yaml --set dataset.cases=6 --set dataset.image_size=128"
# Nets trained on an older simulator's data, or on other data, are not extended with this one's (a selection
# of other arguments is simulated again below).
declare -A trained_on=([train]="$train_args" [validation]="$(validation_args patient)" [selection]="")
for d in train validation selection; do
  stale=$(dataset_mismatch "$sim" "$work/$d" ${trained_on[$d]})
  [ -z "$stale" ] || { echo "train-lite.sh: $stale: move $work away (its nets were trained on it) or pass another WORK_DIR" >&2; exit 2; }
done
echo "== simulating the training airways, an unseen validation airway and 3 unseen airways to choose the depth net's epoch on (kept when simulated before)"
simulate_dataset "$sim" "$work/train" $train_args
simulate_dataset "$sim" "$work/validation" $(validation_args patient)
simulate_dataset "$sim" "$work/selection" $(selection_args patient)

# A finished run is extended (or left alone) with --resume; a fresh one starts when there is no checkpoint.
resume_flag() { [ -f "$1/checkpoint.pt" ] && echo --resume || true; }

echo "== training the ego-motion net (configs/lite/pose.yaml)"
"$train" pose --config configs/lite/pose.yaml --data "$work/train" --out "$work/pose" $(resume_flag "$work/pose")
echo "== training the depth net (configs/lite/depth.yaml)"
"$train" depth --config configs/lite/depth.yaml --real "$work/train" --virtual "$work/train" --pose-net "$work/pose" \
  --validation "$work/validation" --set train.keep_epoch_weights=true --out "$work/depth" $(resume_flag "$work/depth")
# GAN training wanders between epochs, and the epoch of lowest depth RMSE is not the one that tracks best
# (docs/tuning.md): the kept epochs track the selection airways with F+R (choose-epoch.sh's default), the best is
# shipped (which epochs: scripts/datasets.sh).
echo "== choosing the depth net's epoch by tracking 3 unseen airways with F+R (scripts/choose-epoch.sh)"
epoch=$(scripts/choose-epoch.sh "$work/depth" "$work/pose" "$work/selection")

echo "== copying to weights/lite"
mkdir -p weights/lite
cp "$work/pose/pose_net.pt" "$work/pose/pose.yaml" weights/lite/
cp "$work/pose/train_log.csv" weights/lite/pose_train_log.csv
cp "$work/depth/chosen_by_tracking/g_depth.pt" weights/lite/g_depth.pt
cp "$work/depth/chosen_by_tracking/chosen_epoch.yaml" weights/lite/depth_chosen_epoch.yaml
cp "$work/depth/epoch_tracking.md" weights/lite/depth_epoch_tracking.md
cp "$work/depth/depth.yaml" weights/lite/
cp "$work/depth/train_log.csv" weights/lite/depth_train_log.csv
cp "$work/pose/train_log.png" weights/lite/pose_train_log.png
cp "$work/depth/train_log.png" weights/lite/depth_train_log.png
cp "$work/depth/mosaics/epoch_$(printf '%03d' "$epoch").png" weights/lite/depth_mosaic.png
# What each net was trained on, the simulator's version included (reproduce.sh uses these weights only with data of
# the same version; ShippedWeights.TrainedOnThisSimulatorVersion checks it).
cp "$work/pose/training_data.yaml" weights/lite/pose_training_data.yaml
cp "$work/depth/training_data.yaml" weights/lite/depth_training_data.yaml
rm -f weights/lite/generator_version  # what the records above replaced
ls -l weights/lite
