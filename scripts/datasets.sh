# Sourced by the scripts that reuse the datasets they simulated before: one from an older simulator (other
# airways, paths or shading) would otherwise be trained and tested on without a word.
# dataset_version DIR: the generator version DIR/dataset.yaml records (nothing when there is none).
dataset_version() { sed -n 's/^generator_version: //p' "$1/dataset.yaml" 2>/dev/null; }
# dataset_staleness VERSION DIR: why DIR's dataset is not what a simulator of VERSION (`ddvnb-sim --version`)
# writes; prints nothing when it is.
dataset_staleness() {
  local made; made=$(dataset_version "$2")
  [ "$made" = "$1" ] || echo "$2 was simulated by '${made:-an unknown version}', this build simulates '$1'"
}
# simulated_with SIM DIR ARGS...: whether DIR holds the dataset that `SIM dataset ARGS...` simulates (its
# config.yaml is what they print with --print-config).
simulated_with() {
  local sim=$1 dir=$2; shift 2
  [ -f "$dir/dataset.yaml" ] && cmp -s "$dir/config.yaml" <("$sim" dataset "$@" --print-config)
}
# dataset_mismatch SIM DIR [ARGS...]: why DIR's dataset is not the one `SIM dataset ARGS...` simulates (without
# ARGS: not one of SIM's version); prints nothing when it is, or when DIR holds no dataset.
dataset_mismatch() {
  local sim=$1 dir=$2 stale; shift 2
  [ -f "$dir/dataset.yaml" ] || return 0
  stale=$(dataset_staleness "$("$sim" --version)" "$dir")
  if [ -n "$stale" ]; then echo "$stale"
  elif [ $# -gt 0 ] && ! simulated_with "$sim" "$dir" "$@"; then echo "$dir was simulated with other arguments than this run's"
  fi
}
# simulate_dataset SIM DIR ARGS...: simulates DIR with ARGS unless it holds that dataset already (a DIR of other
# arguments is simulated again, with a line saying so).
simulate_dataset() {
  local sim=$1 dir=$2; shift 2
  simulated_with "$sim" "$dir" "$@" && return 0
  [ ! -d "$dir" ] || echo "$dir: simulated with other arguments than these; simulated again" >&2
  rm -rf "$dir"
  "$sim" dataset "$@" --out "$dir"
}
# The unseen airways every depth net is chosen on, in a style (patient or phantom), as `ddvnb-sim dataset`
# arguments; scripts/train-lite.sh and scripts/reproduce.sh simulate them alike, so weights/lite is chosen as
# reproduce.sh chooses its variants. Their seeds are neither training (2024, 77) nor test (7000) seeds.
# Each a whole procedure (into both lungs and back out), as the nets are used. Tracking one costs ~1 min a depth-net
# epoch, so scripts/choose-epoch.sh tries the epochs from 11 on (the last six of the lite configs' 16, in the
# learning rate's decay; weights/lite's pick, epoch 12, tracked its 3 airways at 2.8 mm where epochs 14-16 gave
# 17-19 mm) unless FIRST_EPOCH says otherwise, with F+R (choose-epoch.sh's TRACK_CONFIG).
export FIRST_EPOCH=${FIRST_EPOCH:-11}
# validation_args STYLE: one airway; its RMSE is logged every epoch of a depth training.
validation_args() {
  echo "--config configs/sim/patient.yaml --set dataset.cases=1 --set dataset.sequences_per_case=1" \
       "--set dataset.seed=4242 --set dataset.style=$1 --set dataset.image_size=128"
}
# selection_args STYLE: 3 airways, tracked with every kept epoch by scripts/choose-epoch.sh (~1 min each and epoch).
selection_args() {
  echo "--config configs/sim/patient.yaml --set dataset.cases=3 --set dataset.sequences_per_case=1" \
       "--set dataset.seed=9100 --set dataset.style=$1 --set dataset.image_size=128"
}
