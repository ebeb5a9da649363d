#!/usr/bin/env bash
# Reproduces the paper's tables on simulated data in WORK_DIR/results.md (docs/results.md is that file with a
# reading of it added by hand).
#   scripts/reproduce.sh [WORK_DIR]          (default out/reproduce)
# Environment:
#   PROTOCOLS  "patient phantom-style phantom mismatch" (default: all four)
#     patient       train on 6 patient-style airways (the lite training set), test on 3 unseen ones
#     phantom-style the same airways rendered in the phantom style
#     phantom       the paper's phantom protocol: one airway, right-lung sequences to train, left-lung ones to test
#     mismatch      the world is not the model: patient's nets (trained and chosen on its data, which have the
#                   fisheye lens and the artefacts) track patient's 3 unseen test airways rendered from a body that
#                   is not the CT (configs/sim/mismatch.yaml: a static 2 mm RMS deformation, breathing of 5 mm in
#                   the lower lobes), against the undeformed model, scored in the model's frame
#   VARIANTS   depth-net variants to train and test (default "ours no_rec no_rec_xhat cyclegan"); they are
#              configs/lite/depth.yaml with overrides and configs/lite/cyclegan.yaml, never code forks
#   FRAMES     frames per test sequence (default 0: whole procedures; 300: the trachea only; the test sequences are
#              simulated again when it changes)
#   STARTS     starts each test sequence is tracked from (default 9, at most 9): its true first pose, and for STARTS > 1
#              that pose moved by 0.01 mm along the diagonals of a cube (scripts/tracking.sh's moved_start). The
#              dual loop is chaotic: a start no one could tell apart can move a sequence's ATE by millimetres, so a
#              table of one start per sequence ranks a draw (docs/tuning.md). The figures are means over every
#              sequence and start; the rate is the true starts', each tracked alone on every core.
#   JOBS       depth-net variants trained side by side, one thread each (default 1: one at a time on every core);
#              also the moved starts tracked side by side.
#              On 2 cores JOBS=2 trains two variants in ~30 min where one after the other takes ~45 min: one
#              LibTorch process on two threads scales worse than two on one.
#   SEED       the depth nets' training seed (default 1, the configs'); another seed trains the patient "ours" too
#              instead of taking weights/lite's (seed 1). Give it its own WORK_DIR; symbolic links to another
#              WORK_DIR's PROTOCOL/{train,test,validation} reuse its datasets.
#   REPORT_ONLY=1  train, simulate and track nothing: write the tables from what earlier runs left in WORK_DIR,
#              with "not run" where a variant or protocol has not been run, or its results (tracks, depth maps, the
#              epoch chosen) are of other nets, configs or sequences than WORK_DIR holds now
# The ego-motion net is weights/lite's (it sees only virtual depth, so one net serves every style); the patient
# protocol's "ours" is weights/lite's depth net when weights/lite was trained on this simulator version
# (every generator_version in weights/lite/depth_training_data.yaml; otherwise it is trained like the other
# variants). Every variant keeps every epoch's weights and is tested at the epoch that tracks the protocol's
# selection sequences best with F+R from epoch 11 (scripts/choose-epoch.sh; scripts/datasets.sh says why), as
# weights/lite is chosen: for patient and phantom-style, 3
# unseen airways of the style (scripts/datasets.sh's selection_args, seed 9100); for phantom, whose test is
# another part of its one training airway, 6 right-lung sequences of that airway that the training does not see.
# The validation airway (seed 4242) gives the RMSE logged per epoch.
# Besides the issue's rows, the localisation tables carry two bounds: "true depth + R" (registration on the true
# depth) and "ours, true ego-motion" (ours' depth registered, the true relative poses in the ego-motion loop), and
# the dual loop with flow ego-motion (F+R: configs/lite/track-flow.yaml, one config for every protocol).
# Every training step resumes; tracks and depth maps are kept, and made again when the nets, configs or test
# sequences they were made from have changed. A selection or test dataset simulated with other arguments than
# this run's is simulated again (and the epochs chosen again); training or validation data, which the trained
# nets are of, is refused instead.
# Cost on 2 CPU cores: ~22 min of training and ~20 min of choosing per depth-net variant and protocol (JOBS=1),
# ~1 min per tracked test sequence (a whole procedure), row and start: "ours" alone, STARTS=1, ~25 min a protocol
# (phantom-style and phantom side by side, one thread each, with training and choosing: 75 min).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-out/reproduce}
build=${BUILD_DIR:-build}
protocols=${PROTOCOLS:-patient phantom-style phantom mismatch}
variants=${VARIANTS:-ours no_rec no_rec_xhat cyclegan}
frames=${FRAMES:-0}
report_only=${REPORT_ONLY:-0}
jobs=${JOBS:-1}
seed=${SEED:-1}
starts=${STARTS:-9}
# The environment is input too: a bad value is one line naming it (exit 2), before anything is built or run.
bad_env() { echo "reproduce.sh: $*" >&2; exit 2; }
one_of() { local word=$1 w; shift; for w in "$@"; do [ "$w" = "$word" ] && return 0; done; return 1; }
for p in $protocols; do
  one_of "$p" patient phantom-style phantom mismatch ||
    bad_env "PROTOCOLS: no protocol '$p' (patient, phantom-style, phantom, mismatch)"
done
for v in $variants; do
  one_of "$v" ours no_rec no_rec_xhat cyclegan || bad_env "VARIANTS: no variant '$v' (ours, no_rec, no_rec_xhat, cyclegan)"
done
[[ $frames =~ ^(0|[1-9][0-9]*)$ ]] || bad_env "FRAMES must be 0 (whole procedures) or a whole number >= 1 (got '$frames')"
[[ $jobs =~ ^[1-9][0-9]*$ ]] || bad_env "JOBS must be a whole number >= 1 (got '$jobs')"
[[ $seed =~ ^[0-9]+$ ]] || bad_env "SEED must be a whole number (got '$seed')"
[[ $starts =~ ^[1-9]$ ]] || bad_env "STARTS must be a whole number from 1 to 9 (got '$starts')"
one_of "$report_only" 0 1 || bad_env "REPORT_ONLY must be 0 or 1 (got '$report_only')"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" >&2
sim="$build/sim/ddvnb-sim"
train="$build/train/ddvnb-train"
infer="$build/infer/ddvnb-infer"
source scripts/datasets.sh
source scripts/tracking.sh
source scripts/goals.sh
sim_version=$("$sim" --version)
[ -f weights/lite/pose_net.pt ] || { echo "reproduce.sh: weights/lite/pose_net.pt missing (scripts/train-lite.sh)"; exit 2; }
mkdir -p "$work"
resume_flag() { [ -f "$1/checkpoint.pt" ] && echo --resume || true; }

variant_config() {  # the depth config and overrides of a variant
  [ "$seed" = 1 ] || printf -- '--set train.seed=%s ' "$seed"
  case $1 in
    ours) echo "--config configs/lite/depth.yaml" ;;
    no_rec) echo "--config configs/lite/depth.yaml --set losses.tau1=0 --set losses.tau2=0" ;;
    no_rec_xhat) echo "--config configs/lite/depth.yaml --set losses.tau1=0" ;;
    cyclegan) echo "--config configs/lite/cyclegan.yaml" ;;
  esac
}

# The protocol whose nets a protocol tests: its own, but for mismatch, which changes only what is tracked (so it
# simulates its test alone).
nets_of() { if [ "$1" = mismatch ]; then echo patient; else echo "$1"; fi; }
datasets_of() { if [ "$1" = mismatch ]; then echo test; else echo validation selection train test; fi; }

# The phantom protocol trains on the first phantom_train_sequences right-lung sequences of its airway and chooses
# on the phantom_selection_sequences after them.
phantom_train_sequences=6 phantom_selection_sequences=6

simulate() {  # PROTOCOL [DATASETS] -> $work/PROTOCOL/{train,test,validation,selection} (default: datasets_of)
  local p=$1 dir="$work/$1" datasets=${2:-$(datasets_of "$1")}
  mkdir -p "$dir"
  local common="--set dataset.image_size=128"
  local style=patient; [ "$p" = patient ] || [ "$p" = mismatch ] || style=phantom
  # Model selection for every variant alike, on sequences like the test's that neither training nor test holds:
  # unseen airways of the protocol's style (scripts/train-lite.sh's), or, for the phantom, whose test is the left
  # lung of the one training airway, that airway's right-lung sequences after the training's (unseen airways,
  # tried first, did not order the phantom's epochs as its test does: docs/tuning.md).
  local -A args=([validation]="$(validation_args $style)" [selection]="$(selection_args $style)")
  case $p in
    patient) args[train]="--config configs/sim/patient.yaml --set dataset.cases=6 $common"
             args[test]="--config configs/sim/patient.yaml --set dataset.cases=3 --set dataset.sequences_per_case=1 --set dataset.seed=7000 --set path.frames=$frames $common" ;;
    phantom-style) args[train]="--config configs/sim/patient.yaml --set dataset.cases=6 --set dataset.style=phantom $common"
             args[test]="--config configs/sim/patient.yaml --set dataset.cases=3 --set dataset.sequences_per_case=1 --set dataset.seed=7000 --set dataset.style=phantom --set path.frames=$frames $common" ;;
    phantom) args[train]="--config configs/sim/phantom.yaml --set dataset.sequences_per_case=$phantom_train_sequences $common"
             args[test]="--config configs/sim/phantom.yaml --set path.side=left --set dataset.sequences_per_case=3 --set path.frames=$frames $common"
             args[selection]="--config configs/sim/phantom.yaml --set dataset.first_sequence=$phantom_train_sequences --set dataset.sequences_per_case=$phantom_selection_sequences $common" ;;
    mismatch) args[test]="--config configs/sim/mismatch.yaml --set dataset.cases=3 --set dataset.seed=7000 --set path.frames=$frames $common" ;;
  esac
  # Outputs from an older simulator or of other arguments are never trained on or tested again (checked before
  # anything is added to them); a report of them says so.
  # Selection and test data of other arguments are simulated again below; the nets are of training and
  # validation data, so theirs are refused.
  stale=""
  local d
  for d in $datasets; do
    if [ "$report_only" = 1 ] || [ "$d" = validation ] || [ "$d" = train ]; then
      stale=$(dataset_mismatch "$sim" "$dir/$d" ${args[$d]})
    else
      stale=$(dataset_mismatch "$sim" "$dir/$d")
    fi
    [ -z "$stale" ] || break
  done
  [ "$report_only" = 1 ] && return 0
  if [ -n "$stale" ]; then
    echo "reproduce.sh: $stale: move $dir away to run $p again (REPORT_ONLY=1 reports it as it is)" >&2
    exit 2
  fi
  for d in $datasets; do simulate_dataset "$sim" "$dir/$d" ${args[$d]}; done
}

# The patient "ours" is weights/lite's depth net, when it was trained on frames of this simulator version and
# chosen by tracking as the variants are.
shipped() {  # PROTOCOL VARIANT
  [ "$1" = patient ] && [ "$2" = ours ] && [ "$seed" = 1 ] && [ -f weights/lite/g_depth.pt ] &&
    [ -f weights/lite/depth_chosen_epoch.yaml ] &&
    [ "$(sed -n 's/^  generator_version: //p' weights/lite/depth_training_data.yaml 2>/dev/null | sort -u)" = "$sim_version" ]
}

needs_training() {  # PROTOCOL: whether a variant's nets are not weights/lite's
  local v
  for v in $variants; do shipped "$1" "$v" || return 0; done
  return 1
}

declare -A chosen_here  # the runs chosen (with REPORT_ONLY=1: checked) by this process
find_models() {  # PROTOCOL VARIANT -> $models, a folder of depth.yaml, g_depth.pt, pose.yaml, pose_net.pt
  local p=$1 v=$2 dir="$work/$1/models/$2"
  models=$dir/chosen_by_tracking  # the epoch that tracks the selection airways best, as scripts/train-lite.sh ships
  if shipped "$p" "$v"; then models=weights/lite; return 0; fi
  [ -z "${chosen_here[$dir]:-}" ] || return 0
  if [ "$report_only" = 1 ]; then
    [ -f "$dir/.done" ] && [ -d "$models" ] || return 1
    INFER=$infer scripts/choose-epoch.sh --check "$dir" weights/lite "$work/$p/selection" 2>/dev/null ||
      { echo "$models: chosen on other nets, configs or selection sequences than now; not reported" >&2; return 1; }
    chosen_here[$dir]=1
    return 0
  fi
  mkdir -p "$dir"
  if [ ! -f "$dir/.done" ]; then
    "$train" depth $(variant_config "$v") --set train.keep_epoch_weights=true --real "$work/$p/train" \
      --virtual "$work/$p/train" --validation "$work/$p/validation" --pose-net weights/lite --out "$dir" \
      $(resume_flag "$dir") >&2 || { echo "reproduce.sh: training $dir failed" >&2; exit 1; }
  fi
  # Chosen on every run, so that a selection simulated again is chosen on (the kept tracks of unchanged nets and
  # sequences are only read).
  INFER=$infer scripts/choose-epoch.sh "$dir" weights/lite "$work/$p/selection" >&2 ||
    { echo "reproduce.sh: choosing an epoch of $dir failed" >&2; exit 1; }
  touch "$dir/.done"  # trained
  chosen_here[$dir]=1
}

train_variants() {  # PROTOCOL: trains the variants not trained yet and chooses their epochs, JOBS at a time
  local p=$1 v pids=() dirs=()
  [ "$report_only" = 1 ] && return 0
  # A variant chosen in a subshell is marked here, where find_models is asked again for the tables.
  wait_all() {
    local i
    for i in "${!pids[@]}"; do
      wait "${pids[$i]}" || { echo "reproduce.sh: see ${dirs[$i]}/train.log" >&2; exit 1; }
      chosen_here[${dirs[$i]}]=1
    done
    pids=() dirs=()
  }
  for v in $variants; do
    if [ "$jobs" -le 1 ]; then find_models "$p" "$v"; continue; fi
    if shipped "$p" "$v"; then continue; fi
    dirs+=("$work/$p/models/$v")
    mkdir -p "${dirs[-1]}"
    echo "training and choosing $p/$v (log: ${dirs[-1]}/train.log)" >&2
    ( export DDVNB_THREADS=1; find_models "$p" "$v" ) 2>>"${dirs[-1]}/train.log" &
    pids+=($!)
    [ ${#pids[@]} -lt "$jobs" ] || wait_all
  done
  wait_all
}

# The results kept in DIR count only while they are of the FILES (nets, configs, test sequences) as they are now:
# made again when not, or with REPORT_ONLY=1 not reported.
keep_results() {  # DIR FILES...
  if [ "$report_only" != 1 ]; then fresh_results "$@"; return; fi
  made_from "$@" || { echo "$1: made from other nets, configs or sequences than now; not reported" >&2; return 1; }
}

sequences_of() { find "$work/$1/test/" -name poses.txt -printf '%h\n' | sort; }

run_path() {  # PROTOCOL NAME SEQUENCE START -> WORK/PROTOCOL/runs/NAME/<case>_<seq>, _start<K> added for K >= 1
  echo "$work/$1/runs/$2/$(echo "$3" | sed "s|$work/$1/test/||; s|/|_|g")$([ "$4" = 0 ] || echo "_start$4")"
}

# START 0 is the true first pose, K >= 1 a moved one, "auto" none: the tracker finds it (its paths are start 0's).
track() {  # PROTOCOL NAME SEQUENCE START CONFIG ARGS... -> <run_path>.{txt,hz,json}
  local p=$1 name=$2 seq=$3 start=$4 config=$5; shift 5
  local init="$seq/poses.txt"
  if [ "$start" = auto ]; then init="" start=0; fi
  local out; out=$(run_path "$p" "$name" "$seq" "$start")
  if [ ! -f "$out.json" ]; then
    [ "$report_only" = 1 ] && return 1
    mkdir -p "$(dirname "$out")"
    if [ "$start" != 0 ]; then init="$out.start.txt"; moved_start "$seq/poses.txt" "$start" > "$init"; fi
    track_from "$infer" "$config" "$seq" "$init" "$out" "$@" || exit 1
  fi
  [ -f "$out.hz" ] || sed -n 's/.*(\([0-9.e+]*\) Hz).*/\1/p' "$out.txt" | head -1 > "$out.hz"
  # Evaluated again when the report predates a metric (the trajectory is what costs).
  jq -e 'has("rpe_translation_mean_mm")' "$out.json" >/dev/null 2>&1 || evaluate_track "$infer" "$seq" "$out" || exit 1
}

# The tracker config of a row: the paper's dual loop, or the one with flow ego-motion (EGO flow).
row_config() { if [[ $1 == flow* ]]; then echo configs/lite/track-flow.yaml; else echo configs/lite/track.yaml; fi; }

track_row() {  # PROTOCOL NAME DEPTH_NET MODE EGO SEQUENCE START: one run of a localisation row
  local p=$1 name=$2 v=$3 mode=$4 ego=$5 seq=$6 start=$7 config; config=$(row_config "$5")
  if [ "$v" = gt ]; then
    track "$p" "$name" "$seq" "$start" "$config" --mode r --depth-source gt --gt-depth "$seq/depth"
  elif [ "$ego" = flow_auto ]; then
    track "$p" "$name" "$seq" auto "$config" --mode "$mode" --models "$models"
  elif [ "$ego" = true_ego ]; then
    track "$p" "$name" "$seq" "$start" "$config" --mode "$mode" --models "$models" --ego-motion-source gt \
      --gt-poses "$seq/poses.txt"
  else
    track "$p" "$name" "$seq" "$start" "$config" --mode "$mode" --models "$models"
  fi
}

# JOBS at a time: wait until fewer run (any failure stops the script).
wait_for_slot() { while [ "$(jobs -rp | wc -l)" -ge "$1" ]; do wait -n || exit 1; done; }

ratio_of() {  # FROM_MM FILES... -> mean est / true over the depth-eval range starting at FROM_MM
  local from=$1; shift
  { [ $# -eq 0 ] || jq -r --argjson from "$from" '.by_true_depth[] | select(.from_mm == $from) | .est_over_true | numbers' "$@"; } |
    average
}

# The commit the tables are of ("+ changes" when tracked files but the docs differ from it), for the header.
code_version() {
  local commit; commit=$(git rev-parse --short HEAD 2>/dev/null) || { echo "no git checkout"; return; }
  git diff --quiet HEAD -- . ':!docs' ':!*.md' 2>/dev/null && echo "commit $commit" || echo "commit $commit + changes"
}

# The wall time of each protocol's last run that made anything (training, choosing and tracking what it did not keep
# from before), recorded by the protocol loop below: a run that kept every result leaves the figure of the run that
# made them.
wall_times() {
  local p times=()
  for p in $protocols; do
    [ -f "$work/$p/wall_time_s" ] && times+=("$p $(( ($(cat "$work/$p/wall_time_s") + 30) / 60 )) min")
  done
  if [ ${#times[@]} -eq 0 ]; then echo "not recorded"; else printf '%s, ' "${times[@]}" | sed 's/, $//'; fi
}

header() {  # what was run, on what, how the figures are made
  echo "# Results on simulated data"
  echo
  echo "Written by \`scripts/reproduce.sh\` on $(date -u +%Y-%m-%d), $(code_version) (PROTOCOLS=\"$protocols\", VARIANTS=\"$variants\","
  echo "STARTS=$starts, FRAMES=$frames), lite profile, this machine: $(nproc) CPU cores, no GPU; wall time: $(wall_times)."
  echo "Seeds: training airways \`configs/sim/patient.yaml\` (dataset.seed 2024, 6 cases), unseen test airways dataset.seed"
  echo "7000 (3 cases); phantom protocol \`configs/sim/phantom.yaml\` (seed 77, right lung to train, left lung to test);"
  echo "mismatch protocol \`configs/sim/mismatch.yaml\` (dataset.seed 7000, 3 cases, patient's nets; scored on the model). Nets:"
  echo "\`configs/lite/*.yaml\` (depth nets seed $seed, the ego-motion net weights/lite's); every depth net at the"
  echo "epoch that tracks the protocol's selection sequences best with F+R (\`scripts/choose-epoch.sh\`, the table of epochs in"
  echo "MODELS_DIR/epoch_tracking.md): 3 unseen airways of the style (dataset.seed 9100) for patient and"
  echo "phantom-style, the phantom airway's right-lung sequences" \
       "$((phantom_train_sequences + 1))-$((phantom_train_sequences + phantom_selection_sequences)), which its training"
  echo "does not see, for phantom. Means over the test sequences, each tracked from $starts start$([ "$starts" = 1 ] || echo s) (its true first pose$([ "$starts" = 1 ] || echo ", and that pose moved by 0.01 mm along $((starts - 1)) diagonals of a cube")). Rotation: mean angle of R_gt^T R_est, and the part of it that is roll about the optical axis; RPE:"
  echo "relative pose error over one frame (the motion's drift)."
}

flow_row="ours, flow ego-motion (F+R)"  # the dual loop with the ego-motion measured from the frames' texture
not_run() { echo "| $1 |$(printf ' not run |%.0s' $(seq "$2"))"; }

# The test sequences of the protocol being reported ($seqs) and the files they are made of ($seq_files).
depth_row() {  # PROTOCOL NETS VARIANT: the variant's depth maps of the test sequences against the truth
  local p=$1 nets=$2 v=$3 reports=() seq id est
  # Its stdout is the table's: what trains, chooses and tracks says what it does on stderr.
  if find_models "$nets" "$v" >&2 && [ ${#seqs[@]} -gt 0 ] &&
     keep_results "$work/$p/depth/$v" "$models/depth.yaml" "$models/g_depth.pt" "${seq_files[@]}" >&2; then
    for seq in "${seqs[@]}"; do
      id=$(echo "$seq" | sed "s|$work/$p/test/||; s|/|_|g")
      est="$work/$p/depth/$v/$id"
      if [ ! -d "$est" ] && [ "$report_only" != 1 ]; then
        "$infer" depth --models "$models" --frames "$seq/rgb" --out "$est" >/dev/null 2>&1
      fi
      # Evaluated again when the report predates a metric (the depth maps are what costs).
      if [ -d "$est" ] && ! jq -e 'has("by_true_depth")' "$est.json" >/dev/null 2>&1; then
        "$infer" depth-eval --config "$models/depth.yaml" --gt "$seq/depth" --est "$est" --out "$est.json" >/dev/null
      fi
      [ -f "$est.json" ] && reports+=("$est.json")
    done
  fi
  if [ ${#reports[@]} -eq 0 ] || [ ${#reports[@]} -lt ${#seqs[@]} ]; then not_run "$v" 7; return; fi
  echo "| $v | $(mean_of "${reports[@]}" ssim) | $(mean_of "${reports[@]}" ncc) | $(mean_of "${reports[@]}" mae_mm) |" \
       "$(mean_of "${reports[@]}" rmse_mm) | $(mean_of "${reports[@]}" scale_drift) |" \
       "$(ratio_of 40 "${reports[@]}") | $(ratio_of 80 "${reports[@]}") |"
}

depth_table() {  # PROTOCOL NETS
  echo "### Depth (paper Table II)"
  echo
  echo "| method | SSIM | NCC | MAE (mm) | RMSE (mm) | scale drift | est / true, 40-80 mm | est / true, >= 80 mm |"
  echo "|---|---|---|---|---|---|---|---|"
  local v
  for v in $variants; do depth_row "$1" "$2" "$v"; done
}

localisation_rows() {  # the rows of the variants asked for: "LABEL|DEPTH_NET|MODE[|EGO]", the bound first
  echo "true depth + R|gt|r"
  local v
  for v in $variants; do
    case $v in
      ours) printf '%s\n' "ours w/o R|ours|e" "ours w/o E|ours|r" "ours|ours|er" "ours, true ego-motion|ours|er|true_ego" \
                          "$flow_row|ours|er|flow" "$flow_row, automatic start (no first pose)|ours|er|flow_auto" ;;
      cyclegan) printf '%s\n' "CycleGAN+R|cyclegan|r" "CycleGAN+E|cyclegan|e" "CycleGAN+E+R|cyclegan|er" \
                              "CycleGAN, flow ego-motion (F+R)|cyclegan|er|flow" ;;
    esac
  done
}

track_starts() {  # PROTOCOL NAME DEPTH_NET MODE EGO STARTS: every test sequence from each start
  local p=$1 name=$2 v=$3 mode=$4 ego=$5 row_starts=$6 seq k
  # The true start of every sequence one at a time on every core (its rate is the row's Hz), then the moved
  # starts JOBS at a time, one thread each.
  for seq in "${seqs[@]}"; do track_row "$p" "$name" "$v" "$mode" "$ego" "$seq" 0 || true; done
  for ((k = 1; k < row_starts; k++)); do
    for seq in "${seqs[@]}"; do
      if [ "$jobs" -le 1 ] || [ "$report_only" = 1 ]; then
        track_row "$p" "$name" "$v" "$mode" "$ego" "$seq" $k || true; continue
      fi
      wait_for_slot "$jobs"
      ( export DDVNB_THREADS=1; track_row "$p" "$name" "$v" "$mode" "$ego" "$seq" $k || true ) &
    done
  done
  wait_for_slot 1
}

# localisation_row PROTOCOL NETS ROW: the row's runs tracked (or kept) and its line of the table; the row's ATE,
# SR-5, SR-10 and Hz go into row_ate, row_sr5, row_sr10, row_hz (goals_line), its line by airway generation into
# generation_rows.
localisation_row() {
  local p=$1 nets=$2 label v mode ego name inputs row_starts k seq f runs=() by_sequence="" by_start=() start_runs
  local seq_runs hz starts_range
  IFS='|' read -r label v mode ego <<< "$3"
  name="${v}_$mode${ego:+_$ego}"
  inputs=("$(row_config "$ego")" "${seq_files[@]}")
  if [ "$v" != gt ]; then
    find_models "$nets" "$v" >&2 || { not_run "$label" 10; return; }
    inputs+=("$models"/{depth.yaml,g_depth.pt,pose.yaml,pose_net.pt})
  fi
  keep_results "$work/$p/runs/$name" "${inputs[@]}" >&2 || { not_run "$label" 10; return; }
  row_starts=$starts  # an automatic start has no first pose to move
  [ "$ego" != flow_auto ] || row_starts=1
  track_starts "$p" "$name" "$v" "$mode" "$ego" "$row_starts" >&2
  for ((k = 0; k < row_starts; k++)); do
    start_runs=()
    for seq in "${seqs[@]}"; do
      f="$(run_path "$p" "$name" "$seq" $k).json"
      if [ -f "$f" ]; then runs+=("$f") start_runs+=("$f"); fi
    done
    by_start+=("$(mean_of "${start_runs[@]}" ate_mean_mm)")
  done
  if [ ${#seqs[@]} -eq 0 ] || [ ${#runs[@]} -lt $((${#seqs[@]} * row_starts)) ]; then not_run "$label" 10; return; fi
  for seq in "${seqs[@]}"; do
    seq_runs=()
    for ((k = 0; k < row_starts; k++)); do seq_runs+=("$(run_path "$p" "$name" "$seq" $k).json"); done
    by_sequence+="${by_sequence:+ / }$(mean_of "${seq_runs[@]}" ate_mean_mm)"
  done
  hz=$(for seq in "${seqs[@]}"; do cat "$(run_path "$p" "$name" "$seq" 0).hz"; done | average 1)
  starts_range=$(printf '%s\n' "${by_start[@]}" | sort -g | sed -n '1p;$p' | paste -sd- | sed 's/-/ - /')
  row_ate[$label]=$(mean_of "${runs[@]}" ate_mean_mm) row_sr5[$label]=$(mean_of "${runs[@]}" sr5_percent)
  row_sr10[$label]=$(mean_of "${runs[@]}" sr10_percent) row_hz[$label]=$hz
  echo "| $label | ${row_ate[$label]} | ${row_sr5[$label]} |" \
       "${row_sr10[$label]} | $(mean_of "${runs[@]}" rotation_mean_deg) |" \
       "$(mean_of "${runs[@]}" roll_mean_deg) |" \
       "$(mean_of "${runs[@]}" rpe_translation_mean_mm) / $(mean_of "${runs[@]}" rpe_rotation_mean_deg) | $hz |" \
       "$by_sequence | ${by_start[0]} | $starts_range |"
  generation_rows+=("$(generation_row "$label" "${runs[@]}")")
}

localisation_tables() {  # PROTOCOL NETS: the table of every row, the one by airway generation, the goals
  echo
  echo "### Localisation (paper Tables III/IV)"
  echo
  echo "| method | ATE (mm) | SR-5 (%) | SR-10 (%) | rotation (deg) | roll (deg) | RPE (mm / deg per frame) | Hz (offline, incl. depth net) | ATE by sequence (mm) | ATE from the true start (mm) | ATE by start, lowest - highest (mm) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  generation_rows=()
  unset row_ate row_sr5 row_sr10 row_hz
  declare -gA row_ate row_sr5 row_sr10 row_hz
  local row rows
  mapfile -t rows < <(localisation_rows)
  for row in "${rows[@]}"; do localisation_row "$1" "$2" "$row"; done
  if [ ${#generation_rows[@]} -gt 0 ]; then
    echo
    echo "By airway generation (ATE mm / SR-5 %, the frames of each group of every run), and the tracker's losses:"
    echo
    echo "| method | trachea (0) | 1-2 | 3-4 | 5+ | rotation / roll past the trachea (deg) | frames lost (a run) | recoveries (slowest, frames) | lost at the end (frames, a run) |"
    echo "|---|---|---|---|---|---|---|---|---|"
    printf '%s\n' "${generation_rows[@]}"
  fi
  echo
  goals_line
  [ -z "${row_ate[$flow_row]:-}" ] || { echo; goals_line "$flow_row"; }
}

# The tables are written beside results.md and renamed onto it at the end: an interrupted run leaves the last
# whole one.
sections="$work/.results-sections.$$"
trap 'rm -f "$sections" "$work/.results.$$" "$work/.protocol-start.$$"' EXIT
: > "$sections"
for p in $protocols; do
  echo "== protocol $p" >&2
  protocol_start=$SECONDS
  touch "$work/.protocol-start.$$"
  nets=$(nets_of "$p")
  # Another protocol's nets need that protocol's data only where they are not weights/lite's.
  [ "$nets" = "$p" ] || ! needs_training "$nets" || simulate "$nets" "validation selection train"
  simulate "$p"
  train_variants "$nets"
  mapfile -t seqs < <(sequences_of "$p" 2>/dev/null)
  mapfile -t seq_files < <(sequence_inputs "${seqs[@]}")
  {
    echo
    echo "## Protocol: $p"
    echo
    [ -z "$stale" ] || { echo "**Stale:** $stale; its tables are from that simulator."; echo; }
    depth_table "$p" "$nets"
    localisation_tables "$p" "$nets"
  } >> "$sections"
  # What a run rewrites whatever it keeps (the record of the inputs) is not something made.
  if [ "$report_only" != 1 ] &&
     [ -n "$(find "$work/$p" -type f -newer "$work/.protocol-start.$$" ! -name inputs.sha1 -print -quit)" ]; then
    echo $((SECONDS - protocol_start)) > "$work/$p/wall_time_s"
  fi
done
{
header
cat "$sections"
cat <<'PAPER'

## The paper's own figures (for comparison; not reproduced here)

Real silicone phantom and in-vivo patient data, NVIDIA RTX 3090, paper profile (256x256, full-width nets), Powell
registration; the paper's Tables II-IV. EndoSLAM is not reproduced in this project.

| depth (Table II) | phantom SSIM | NCC | RMSE (mm) | scale drift | patient SSIM | NCC | RMSE (mm) | scale drift |
|---|---|---|---|---|---|---|---|---|
| EndoSLAM* (scale aligned) | 0.918 | 0.822 | 7.832 | - | 0.796 | 0.738 | 9.919 | - |
| CycleGAN | 0.914 | 0.911 | 7.038 | -0.256 | 0.786 | 0.846 | 13.260 | -0.789 |
| Ours w/o L_rec | 0.916 | 0.919 | 6.171 | -0.278 | 0.832 | 0.847 | 9.936 | -0.475 |
| Ours w/o L_rec_xhat | 0.923 | 0.899 | 6.014 | -0.152 | 0.851 | 0.828 | 8.549 | -0.276 |
| Ours | 0.931 | 0.901 | 5.727 | -0.160 | 0.862 | 0.830 | 7.631 | -0.034 |

| localisation (Tables III/IV) | phantom ATE (mm) | SR-5 | SR-10 | Hz | patient ATE (mm) | SR-5 | SR-10 | Hz |
|---|---|---|---|---|---|---|---|---|
| EndoSLAM* | 16.68 | 6.1 % | 30.6 % | 141 | 12.48 | 5.7 % | 29.0 % | 141 |
| CycleGAN+R | 12.28 | 52.8 % | 73.5 % | 3.8 | 15.13 | 21.7 % | 54.5 % | 3.8 |
| CycleGAN+E | 9.08 | 11.4 % | 47.0 % | 43 | 15.58 | 12.2 % | 58.0 % | 43 |
| CycleGAN+E+R | 7.45 | 42.0 % | 79.6 % | 33.9 | 30.8 | 8.5 % | 21.0 % | 12.2 |
| Ours w/o R | 9.65 | 9.8 % | 61.6 % | 43 | 11.13 | 2.8 % | 38.0 % | 43 |
| Ours w/o E | 7.35 | 50.2 % | 70.2 % | 3.8 | 15.97 | 26.3 % | 53.8 % | 3.8 |
| Ours | 4.7 | 59.2 % | 88.7 % | 33.9 | 6.49 | 47.1 % | 85.0 % | 12.2 |
PAPER
} > "$work/.results.$$"
mv "$work/.results.$$" "$work/results.md"
cat "$work/results.md"
