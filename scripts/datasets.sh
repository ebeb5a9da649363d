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
