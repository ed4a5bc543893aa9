#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan + coverage) and runs
# each for a short fixed time from the committed seed corpus in fuzz/corpus/<target>/.
#   tools/ci-fuzz.sh [BUILD_DIR]        (default: build-fuzz next to the sources)
# Environment: FUZZ_SECONDS per target (default 25), JOBS (default 2), CXX (default
# clang++-14). With FUZZ_DETERMINISTIC=1 (what .ci/run uses) each target runs a fixed
# number of inputs from seed 1 (about 20 s each here), so CI replays exactly the inputs
# that passed before landing; FUZZ_SECONDS then only caps a slow machine. New inputs the fuzzer finds go to BUILD_DIR/fuzz-corpus/<target>, never
# into the repository; a crash leaves BUILD_DIR/fuzz-artifacts/<target>-crash-* and
# makes the script fail (turn it into a regression test in tests/, see
# docs/bad-input.md).
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$src/build-fuzz}"
jobs="${JOBS:-2}"
seconds="${FUZZ_SECONDS:-25}"
cxx="${CXX:-clang++-14}"
targets=(load_series mesh_file configuration)
declare -A runs=([load_series]=150000 [mesh_file]=5000 [configuration]=200000)
start=$(date +%s)

command -v "$cxx" >/dev/null || { echo "ci-fuzz: $cxx not found (tools/setup.sh installs clang-14)" >&2; exit 1; }
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKNEESIM_FUZZ=ON -DKNEESIM_BUILD_TESTS=OFF
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"
built=$(date +%s)

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export LSAN_OPTIONS="suppressions=$src/tools/lsan-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"
  mkdir -p "$work" "$build/fuzz-artifacts"
  echo "ci-fuzz: $t (at most $seconds s)"
  # -max_len bounds every input (and so what the readers and assimp build from it);
  # -timeout flags a single input that takes over 10 s (a hang); -rss_limit_mb an
  # input that makes the process grow past 2 GB.
  fixed=()
  if [ "${FUZZ_DETERMINISTIC:-0}" = 1 ]; then fixed=(-seed=1 -runs="${runs[$t]}"); fi
  if ! "$build/fuzz/fuzz_$t" "${fixed[@]}" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
      "$work" "$src/fuzz/corpus/$t" > "$build/fuzz-$t.log" 2>&1; then
    failed+=("$t")
    tail -n 60 "$build/fuzz-$t.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$build/fuzz-$t.log" | sed "s/^/  $t /" || true
done
end=$(date +%s)
echo "ci-fuzz: build $((built - start)) s, fuzzing $((end - built)) s, total $((end - start)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "ci-fuzz: FAILED: ${failed[*]}; inputs in $build/fuzz-artifacts/" >&2
  exit 1
fi
