#!/usr/bin/env bash
# Screening: a collision screen (`armflow screen`, its threshold chosen by measurement) for
# every shipped unconditioned model, then each model evaluated without and with it, f32 and
# int8, three sampling seeds of 10,000 samples, in one run. bench/report.py --screen renders
# the results as the "Screening" section of BENCHMARKS.md.
#
# Usage: bench/screen.sh    (about 6 minutes on two cores, QEMU included)
# Env:   SCREEN_OUT  where the results go (default target/bench-report/screen)
#        ARMFLOW     the CLI (default target/release/armflow, built first)
#        SHIP=1      also copy each screen whose chosen threshold keeps the fidelity bound to
#                    weights/STEM.screen (the shipped files), and remove that file where it
#                    does not
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
out="${SCREEN_OUT:-$root/target/bench-report/screen}"
mkdir -p "$out"
source bench/cli.sh
use_armflow
# scene file : weight stem
pairs="seed:two-link three-link:three-link four-link:four-link eight-link:eight-link cluttered:cluttered panda-shelf:panda-shelf ur5-cell:ur5-cell iiwa-cell:iiwa-cell"
# The screen's size where it is not the default 64 x 2: measured (one run, 40,000 fresh model
# samples at the chosen threshold, with libm's sine before the features took the integer one),
# 32 x 2 passes as many free samples on the seed scene (100.00% of those kept, against 100.00%)
# and on three-link (99.95% against 99.99%) at a quarter of the multiply-accumulates; on every
# other scene it loses 0.5-4 points.
size_of() {
  case "$1" in
    two-link|three-link) echo "--channels 32 --blocks 2" ;;
    *) echo "" ;;
  esac
}
for pair in $pairs; do
  scene="${pair%%:*}"; stem="${pair##*:}"
  s="$out/$stem.screen"
  # shellcheck disable=SC2046 # the size is two flags, split on purpose
  /usr/bin/time -f "%e" -o "$out/$stem-screen-seconds.txt" \
    "$ARMFLOW" screen --json --scene "scenes/$scene.toml" --weights "weights/$stem.postcard" $(size_of "$stem") --out "$s" > "$out/$stem-screen.json"
  for kind in f32 int8; do
    w="weights/$stem.postcard"
    [[ $kind == int8 ]] && w="weights/$stem.int8.postcard"
    [[ -f $w ]] || continue
    "$ARMFLOW" eval --json --scene "scenes/$scene.toml" --weights "$w" --seeds 0,1,2 > "$out/$stem-$kind-plain.json"
    "$ARMFLOW" eval --json --scene "scenes/$scene.toml" --weights "$w" --seeds 0,1,2 --screen "$s" > "$out/$stem-$kind-screened.json"
  done
  if [[ "${SHIP:-0}" == 1 ]] && python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["fidelity_kept"] else 1)' "$out/$stem-screen.json"; then
    cp "$s" "weights/$stem.screen"
  elif [[ "${SHIP:-0}" == 1 ]]; then
    rm -f "weights/$stem.screen"
  fi
  echo "screen $stem: done" >&2
done

# The Cortex-M4F image (QEMU, -icount shift=0, seed 7, 1,000 ticks) of every scene with a
# shipped screen and a quantised model: the loop without and with the screen (f32, from
# flash), each beside uniform rejection with the same exact check.
for pair in $pairs; do
  scene="${pair%%:*}"; stem="${pair##*:}"
  [[ -f "weights/$stem.screen" && -f "weights/$stem.int8.postcard" ]] || continue
  for kind in plain screened; do
    if [[ $kind == screened ]]; then export ARMFLOW_SCREEN="weights/$stem.screen"; else unset ARMFLOW_SCREEN; fi
    ARMFLOW_SCENE="scenes/$scene.toml" ARMFLOW_WEIGHTS="weights/$stem.int8.postcard" \
      firmware-sim/qemu.sh --icount | tail -n 1 > "$out/$stem-m4-$kind.json"
  done
  unset ARMFLOW_SCREEN
  echo "screen $stem: M4 done" >&2
done
