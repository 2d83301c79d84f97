# Sourced by the bench scripts, from the repository's root: the one way they find the CLI.
#
# use_armflow: ARMFLOW as given, or else target/release/armflow, built first (its build output
# on stderr, so it stays out of a script's results).
use_armflow() {
  if [[ -z "${ARMFLOW:-}" ]]; then
    cargo build --release -j 2 -p armflow-trainer >&2
    ARMFLOW="$(pwd)/target/release/armflow"
  fi
}
