#!/usr/bin/env bash
# Builds the firmware image (thumbv7em-none-eabihf, release) and runs it in QEMU on mps2-an386
# with a Cortex-M4, capturing its semihosting output. The last line printed is one JSON object:
# the image's report (instructions per sample and per collision check among it) plus
# `flash_bytes` and `ram_bytes` from llvm-size.
#
# Usage: firmware-sim/qemu.sh [--icount | --no-icount] [--ram-weights] [--m0] [--speed]
#                             [--profile NAME] [--timeout SECS]
#   --icount       run under `-icount shift=0` (the default): SysTick counts instructions, so
#                  the instruction figures are exact (to the 40-instruction SysTick quantum)
#   --no-icount    run on QEMU's real-time clock (faster); instruction figures become null
#   --ram-weights  build the variant that decodes the weights into a RAM copy at boot
#   --m0           build for ARMv6-M (thumbv6m-none-eabi) and run on QEMU's `microbit` machine
#                  (nRF51822, Cortex-M0, 16 MHz: one SysTick tick is 62.5 instructions); implies
#                  --speed
#   --speed        build with the `firmware-speed` profile (opt-level 3) instead of `firmware`
#                  (optimised for size; see the workspace Cargo.toml for the measured trade)
#   --profile NAME build with cargo profile NAME instead (over --m0's and --speed's): the
#                  cross-checks in tests/firmware.rs build the M0 with `firmware`, so that both
#                  cores share one host-side build (build script, its dependencies, proc macros)
#   --timeout S    give up after S seconds (default 600)
# Env: ARMFLOW_WEIGHTS (blob to embed), ARMFLOW_SCENE (scene to build for, default the seed
#      scene; e.g. ARMFLOW_WEIGHTS=weights/panda-shelf.postcard
#      ARMFLOW_SCENE=scenes/panda-shelf.toml for the Panda), both relative to the workspace root,
#      ARMFLOW_IMAGE_SEED, ARMFLOW_IMAGE_TICKS, ARMFLOW_IMAGE_SAMPLES, ARMFLOW_IMAGE_BASELINE,
#      ARMFLOW_IMAGE_GOALS (pose or position goals to serve reach requests for, with weights
#      conditioned on that kind of goal)
#      (see build.rs),
#      CARGO_TARGET_DIR, CARGO_BUILD_JOBS (default 2), QEMU (default qemu-system-arm).
# Exit status: the image's (0 after a run, the boot error's code on refused weights, 1 on a
# panic, 99 on a hard fault), 124 on a timeout, 2 when the build fails.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
target=thumbv7em-none-eabihf
machine=(-M mps2-an386 -cpu cortex-m4)
icount=(-icount shift=0)
features=()
profile=firmware
profile_named=
timeout_s=600

while [[ $# -gt 0 ]]; do
  case "$1" in
    --icount) icount=(-icount shift=0); shift ;;
    --no-icount) icount=(); shift ;;
    --ram-weights) features=(--features ram-weights); shift ;;
    --m0) target=thumbv6m-none-eabi; machine=(-M microbit -cpu cortex-m0); profile=firmware-speed; shift ;;
    --speed) profile=firmware-speed; shift ;;
    --profile) profile_named="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    *) echo "qemu.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

[[ -n "$profile_named" ]] && profile="$profile_named"

command -v "${QEMU:-qemu-system-arm}" >/dev/null 2>&1 || {
  echo "qemu.sh: ${QEMU:-qemu-system-arm} not found: install qemu-system-arm (.ci/test does)" >&2
  exit 2
}

elf="$(cargo build --manifest-path "$here/../Cargo.toml" -p armflow-firmware-sim --bin image \
        --profile "$profile" --target "$target" -j "${CARGO_BUILD_JOBS:-2}" "${features[@]}" \
        --message-format=json-render-diagnostics \
      | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)" || true
[[ -n "$elf" && -f "$elf" ]] || { echo "qemu.sh: the image did not build" >&2; exit 2; }

size_tool="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/llvm-size"
[[ -x "$size_tool" ]] || size_tool="$(command -v llvm-size || command -v arm-none-eabi-size || true)"
[[ -n "$size_tool" ]] || { echo "qemu.sh: no llvm-size: rustup component add llvm-tools" >&2; exit 2; }
# Berkeley format: text (code + rodata + vectors, in flash), data (in flash and RAM), bss (RAM).
read -r text data bss _ < <("$size_tool" "$elf" | tail -n 1)
echo "llvm-size: text $text data $data bss $bss ($(basename "$elf"))"

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
set +e
timeout "$timeout_s" "${QEMU:-qemu-system-arm}" "${machine[@]}" -nographic \
  -monitor none -serial none -semihosting-config enable=on,target=native "${icount[@]}" \
  -kernel "$elf" > "$log"
rc=$?
set -e
[[ $rc == 124 ]] && echo "qemu.sh: timed out after ${timeout_s}s" >&2

last="$(tail -n 1 "$log")"
head -n -1 "$log"
if [[ "$last" == "{"*"}" ]]; then
  extra="\"flash_bytes\":$((text + data)),\"ram_bytes\":$((data + bss))"
  if [[ ${#icount[@]} == 0 ]]; then
    last="$(sed -E 's/"(instructions_[a-z_]+|measure_overhead_instructions|boot_instructions)":[0-9.]+/"\1":null/g' <<<"$last")"
  fi
  echo "${last%\}},$extra}"
else
  echo "$last"
fi
exit "$rc"
