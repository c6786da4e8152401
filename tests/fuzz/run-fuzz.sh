#!/usr/bin/env bash
# Bounded libFuzzer run of the EB1/EB2 parser (tests/fuzz/fuzz_protocol.c on native/protocol.c).
#   bash tests/fuzz/run-fuzz.sh [SECONDS]     (default 60)
# Builds native/build/fuzz_protocol with clang-14 (libFuzzer + ASan + UBSan), fuzzes a temporary
# copy of tests/fuzz/corpus (the repo's corpus is never written) with tests/fuzz/eb1.dict, and
# prints one summary line. Exits non-zero on a crash, a sanitizer report, a hang or a build
# failure; crash inputs are kept in native/build/fuzz-artifacts/. A timeout guards the whole run.
set -euo pipefail
cd "$(dirname "$0")/../.."

secs="${1:-60}"
[[ "$secs" =~ ^[0-9]+$ ]] && [ "$secs" -ge 1 ] || { echo "fuzz: SECONDS must be a positive integer, got '$secs'" >&2; exit 2; }
cc="${FUZZ_CC:-clang-14}"
command -v "$cc" >/dev/null || { echo "fuzz: $cc not found (apt-get install -y clang-14)" >&2; exit 1; }

bin=native/build/fuzz_protocol
mkdir -p native/build
"$cc" -g -O1 -std=c11 -Wall -Wextra -Werror -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Inative -o "$bin" tests/fuzz/fuzz_protocol.c native/protocol.c

work="$(mktemp -d "${TMPDIR:-/tmp}/fuzz-protocol.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus" "$work/artifacts"
cp tests/fuzz/corpus/* "$work/corpus/"
log="$work/fuzz.log"

start=$(date +%s)
rc=0
# libFuzzer stops itself at -max_total_time; the outer timeout only catches a hung process.
timeout -k 10 "$((secs + 60))" "$bin" "$work/corpus" \
  -dict=tests/fuzz/eb1.dict -max_total_time="$secs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 >"$log" 2>&1 || rc=$?
elapsed=$(( $(date +%s) - start ))

execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -n 1)
artifacts=$(ls -A "$work/artifacts")
if [ "$rc" -ne 0 ] || [ -n "$artifacts" ] || [ -z "$execs" ]; then
  tail -n 60 "$log" >&2
  if [ -n "$artifacts" ]; then
    mkdir -p native/build/fuzz-artifacts
    cp "$work/artifacts/"* native/build/fuzz-artifacts/
    echo "fuzz: crash inputs kept in native/build/fuzz-artifacts/: $(echo "$artifacts" | tr '\n' ' ')" >&2
  fi
  [ "$rc" -eq 124 ] && echo "fuzz: protocol parser (EB1+EB2): hung, killed after $((secs + 60)) s" >&2
  echo "fuzz: protocol parser (EB1+EB2): FAILED (exit $rc) after ${execs:-?} execs in $elapsed s" >&2
  exit 1
fi
echo "fuzz: protocol parser (EB1+EB2): $execs execs in $elapsed s, no crash"
