#!/usr/bin/env bash
# Rebuild public/wasm/ebike.wasm from native/*.c with Debian's Emscripten.
# The output is committed and a test checks that this script reproduces it byte
# for byte, so the flags below must stay deterministic (no debug info, no paths).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here/../public/wasm/ebike.wasm}"
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
command -v emcc >/dev/null || { echo "emcc not found: apt-get install -y emscripten node-acorn" >&2; exit 1; }
# Every function a header declares under its prefix is exported: header:prefix pairs.
# firmware.c, actuator.c and protocol.c are linked for actuatorLoop.c and board.c; their own
# API stays internal. board.c and rig.c put the board in the loop with the plant. plant.c
# dispatches to thesis.c and road.c (with road_*.c, one file per element, in name order so
# the output stays byte-reproducible); grade.c and hybrid.h serve both models.
export_headers="plant.h:plant_ actuatorLoop.h:loop_ board.h:board_ rig.h:rig_"
exports=$(for hp in $export_headers; do
  sed -n "s/^[a-z0-9_ ]*\*\? *\(${hp#*:}[a-z0-9_]*\)(.*/_\1/p" "$here/${hp%%:*}"
done | sort -u | paste -sd, -)
cd "$here"
# Speed (wasm fixed-step was 0.7× native): -O3 unrolls hy_dp_step's stage loops, which
# lets clang drop the stage states the inlined rhs never reads (natively gcc -O2
# vectorizes those loops instead); -fno-builtin-memcpy keeps hy_copy a loop, since
# clang made it a call to musl's memcpy, about 15 % of the time. Neither flag
# changes floating-point results (the native-vs-wasm test checks every bit).
# -flto lets clang inline across files (road.c calls road_controller.c's currents, grade.c's
# lookups in every evaluation): the road model's bench ride 5-6 % less CPU time, the thesis
# fixed step about 4 % more (still 0.87× native); -O2 -flto measured the same as -O3 -flto on
# the road ride. -msimd128 is left out: not every browser the dashboard serves runs it.
emcc -O3 -flto -fno-builtin-memcpy -std=c11 -ffp-contract=off -Wall -Wextra -Werror \
  --no-entry -sSTANDALONE_WASM -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=1MB -sTOTAL_STACK=64KB \
  -sEXPORTED_FUNCTIONS="[_malloc,_free,${exports}]" \
  -o "$out" plant.c thesis.c grade.c road.c $(ls road_*.c 2>/dev/null | LC_ALL=C sort) \
  actuatorLoop.c firmware.c actuator.c protocol.c board.c rig.c
