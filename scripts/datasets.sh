# Sourced by the scripts that reuse the datasets they simulated before: one from an older simulator (other
# airways, paths or shading) would otherwise be trained and tested on without a word.
# dataset_staleness SIM DIR: why DIR/dataset.yaml is not what SIM simulates now; prints nothing when it is.
dataset_staleness() {
  local made now
  made=$(sed -n 's/^generator_version: //p' "$2/dataset.yaml" 2>/dev/null)
  now=$("$1" --version)
  [ "$made" = "$now" ] || echo "$2 was simulated by '${made:-an unknown version}', this build simulates '$now'"
}
