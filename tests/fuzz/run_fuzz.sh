#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each one on its seed corpus.
#   tests/fuzz/run_fuzz.sh [SECONDS_PER_TARGET] [BUILD_DIR]
# SECONDS_PER_TARGET defaults to 30; BUILD_DIR to build-fuzz/ at the repository root.
# Environment: JOBS (build parallelism, default 1), FUZZ_TARGETS (space-separated subset,
# default all), FUZZ_RUNS (stop after this many executions instead of after the time),
# FUZZ_ARGS (extra libFuzzer flags). Targets run one after another, one process each.
# Each target reads its seeds (tests/fuzz/corpus/<target>) and the inputs of crashes already
# fixed (tests/data/fuzz/<target>); new corpus entries go to BUILD_DIR/corpus/<target> (the
# checked-in folders stay as they are), crash inputs to BUILD_DIR/artifacts/<target>/, logs to
# BUILD_DIR/logs/.
# Exit status: 0 when no target found anything, 1 when any crashed, leaked, timed out or
# broke an invariant, 2 when the build failed.
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
seconds=${1:-30}
build=${2:-$root/build-fuzz}
jobs=${JOBS:-1}
targets=${FUZZ_TARGETS:-"bvh asf amc obj gltf bundle object_points goal_submit"}
mkdir -p "$build"
build=$(cd "$build" && pwd)

declare -A dicts=([bvh]=bvh [asf]=asf [amc]=amc [obj]=obj [gltf]=gltf)

echo "[fuzz] configuring and building into $build (-j$jobs)"
if ! CC=${CC:-clang} CXX=${CXX:-clang++} cmake -G Ninja -S "$root/tests/fuzz" -B "$build" >"$build/configure.log" 2>&1; then
  cat "$build/configure.log"; echo "[fuzz] configure failed"; exit 2
fi
build_targets=()
for t in $targets; do build_targets+=("fuzz_$t"); done
if ! cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"; then
  echo "[fuzz] build failed"; exit 2
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=()
summary=()
for t in $targets; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  args=(-print_final_stats=1 -timeout=20 -rss_limit_mb=2560 -max_len=8192 "-artifact_prefix=$artifacts/")
  if [[ -n ${FUZZ_RUNS:-} ]]; then args+=("-runs=$FUZZ_RUNS"); else args+=("-max_total_time=$seconds"); fi
  [[ -n ${dicts[$t]:-} ]] && args+=("-dict=$root/tests/fuzz/dict/${dicts[$t]}.dict")
  # shellcheck disable=SC2206
  [[ -n ${FUZZ_ARGS:-} ]] && args+=($FUZZ_ARGS)
  echo "[fuzz] $t: ${args[*]}"
  start=$(date +%s%N)
  # Seeds, then the inputs of fixed crashes (tests/data/fuzz/<target>, also read by
  # tests/unit/test_fuzz_regressions.cpp), so every run replays them first.
  inputs=("$corpus" "$root/tests/fuzz/corpus/$t")
  [[ -d $root/tests/data/fuzz/$t ]] && inputs+=("$root/tests/data/fuzz/$t")
  "$build/fuzz_$t" "${args[@]}" "${inputs[@]}" >"$log" 2>&1
  status=$?
  elapsed=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  units=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  units=${units:-0}
  rate=$(awk -v u="$units" -v s="$elapsed" 'BEGIN { r = 0; if (s + 0 > 0) r = u / s; printf "%d", r }')
  if ((status != 0)); then
    failed+=("$t")
    result="FAILED (exit $status)"
    # The report: the sanitizer's or libFuzzer's lines, and where the input was saved.
    grep -E "ERROR: |SUMMARY: |runtime error|invariant broken|Test unit written|deadly signal" "$log" | head -20
  else
    result="ok"
  fi
  line=$(printf "%-14s %12s executions %8s s %8s exec/s  %s" "$t" "$units" "$elapsed" "$rate" "$result")
  echo "[fuzz] $line"
  summary+=("$line")
done

echo "[fuzz] summary (logs in $build/logs):"
printf '  %s\n' "${summary[@]}"
if ((${#failed[@]})); then
  echo "[fuzz] FAILED: ${failed[*]} (inputs under $build/artifacts/)"
  exit 1
fi
echo "[fuzz] no crash, leak, timeout or broken invariant"
