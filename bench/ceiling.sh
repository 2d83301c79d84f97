#!/usr/bin/env bash
# Where the models' collisions are: the trainer's `ceiling` example on shipped models and on
# the capacity sweep's largest points (those present in target/capacity). bench/report.py
# renders what it writes as the "Ceiling" section of BENCHMARKS.md.
#
# Usage: bench/ceiling.sh            (about 10 minutes on two cores; a model 1.5 to 3 minutes)
# Env:   CEILING_OUT    where the results go (default target/ceiling)
#        CAPACITY_OUT   the capacity sweep's results (default target/capacity)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${CEILING_OUT:-$root/target/ceiling}"
cap="${CAPACITY_OUT:-$root/target/capacity}"
mkdir -p "$out"
cargo build --release -j 2 -p armflow-trainer --example ceiling >&2
ceiling="$root/target/release/examples/ceiling"

# name:scene:weights
# name:scene:weights:Euler steps (the shipped files at their own baked solver, which for
# four-link is Euler x 2; the sweep's points at 8).
models=(
  four-link-shipped:four-link:weights/four-link.postcard:2
  four-link-c96-s200k:four-link:"$cap/four-link-c96-b3-d200000-s200000/w.postcard":8
  four-link-c192:four-link:"$cap/four-link-c192-b3-d200000-s20000/w.postcard":8
  panda-shelf-shipped:panda-shelf:weights/panda-shelf.postcard:8
  panda-shelf-c96-s60k:panda-shelf:"$cap/panda-shelf-c96-b3-d200000-s60000/w.postcard":8
  panda-shelf-c192:panda-shelf:"$cap/panda-shelf-c192-b3-d200000-s20000/w.postcard":8
)
for m in "${models[@]}"; do
  IFS=: read -r name scene w k <<<"$m"
  if [[ ! -f "$w" ]]; then
    echo "$name: $w missing (bench/capacity.sh trains it), skipped" >&2
    continue
  fi
  echo "$name" >&2
  "$ceiling" "scenes/$scene.toml" "$w" "$k" > "$out/$name.json.part"
  mv "$out/$name.json.part" "$out/$name.json"
done
