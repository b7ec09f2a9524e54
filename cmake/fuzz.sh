#!/usr/bin/env bash
# Builds the `fuzz` preset and runs each libFuzzer target for SECONDS (default
# 60) on a copy of its seed corpus in build/fuzz/corpus/NAME (the source tree
# is never written; what earlier runs found is kept). Prints each fuzzer's
# executions; exits non-zero on a finding (crash, sanitizer report, leak,
# timeout, out-of-memory), whose input is left in build/fuzz/artifacts/.
#
# The mesh corpus is explored by fuzz_mesh_fast (UBSan, no ASan: ASan makes
# assimp's per-file 16 MiB buffers 100x slower), then every input in it is
# replayed through fuzz_mesh (ASan + UBSan).
#   bash cmake/fuzz.sh [SECONDS]
#   bash cmake/fuzz.sh --ci   # what the test command runs: a fixed seed and a
#                             # fixed number of runs (about a minute each), so
#                             # the result is the same on every run of a commit
set -uo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
limit_scene=() limit_mesh=()
if [ "$seconds" = "--ci" ]; then
  limit_scene=(-seed=1 -runs=300000)
  limit_mesh=(-seed=1 -runs=3000)
  seconds=ci
else
  case "$seconds" in
    ''|*[!0-9]*) echo "usage: $0 [SECONDS|--ci]" >&2; exit 2 ;;
  esac
  limit_scene=(-max_total_time="$seconds")
  limit_mesh=(-max_total_time="$seconds")
fi

cmake --preset fuzz >/dev/null || exit 1
cmake --build build/fuzz -j2 || exit 1

build=build/fuzz
mkdir -p "$build/artifacts"
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
status=0

# run LABEL BINARY CORPUS DICT ARGS...: one libFuzzer run, its log and summary.
run() {
  local label="$1" binary="$2" corpus="$3" dict="$4"
  shift 4
  local log="$build/$label.log"
  "$build/tests/fuzz/$binary" "$corpus" -dict="$dict" -rss_limit_mb=2048 -timeout=30 -max_len=16384 \
      -artifact_prefix="$build/artifacts/$binary-" -print_final_stats=1 "$@" >"$log" 2>&1
  local rc=$?
  local runs
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  echo "$label: exit $rc, ${runs:-?} executions, $(ls "$corpus" | wc -l) corpus inputs (log $log)"
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "$label: FINDING:"
    grep -E 'ERROR|SUMMARY|fuzz_[a-z_]*: |Test unit written|runtime error' "$log" | head -20
  fi
}

for name in scene mesh; do
  mkdir -p "$build/corpus/$name"
  cp -n tests/fuzz/corpus/"$name"/* "$build/corpus/$name"/
done

echo "fuzz_scene: ${seconds}"
run fuzz_scene fuzz_scene "$build/corpus/scene" tests/fuzz/scene.dict "${limit_scene[@]}"
echo "fuzz_mesh_fast: ${seconds}"
run fuzz_mesh_fast fuzz_mesh_fast "$build/corpus/mesh" tests/fuzz/mesh.dict "${limit_mesh[@]}"
echo "fuzz_mesh: replaying the mesh corpus under ASan"
run fuzz_mesh_replay fuzz_mesh "$build/corpus/mesh" tests/fuzz/mesh.dict -runs=0
exit "$status"
