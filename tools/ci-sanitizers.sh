#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of kneesim and its unit tests.
#   tools/ci-sanitizers.sh [BUILD_DIR]      (default: build-asan next to the sources)
# Configures a separate RelWithDebInfo build with KNEESIM_SANITIZE=ON (kneesim's own
# code instrumented, dependencies not), builds the library, the command line and the
# tests, and runs ctest. Any sanitizer finding aborts the test that triggers it, so the
# script fails. Environment: JOBS (default 2), KNEESIM_SANITIZE_EXCLUDE (a ctest -E
# regex of tests to leave out, default: none).
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$src/build-asan}"
jobs="${JOBS:-2}"
start=$(date +%s)

# KNEESIM_PYTHON=OFF: an ASan-instrumented extension cannot be imported by Debian's
# uninstrumented python3 (the ASan runtime must be loaded first, LD_PRELOAD, which then
# instruments the interpreter and pytest too, with their own leak reports); the
# module's code is the library's, which these tests run instrumented.
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKNEESIM_SANITIZE=ON -DKNEESIM_PYTHON=OFF
cmake --build "$build" -j "$jobs"
built=$(date +%s)

# detect_leaks: the tests and the command line must not leak either.
# halt_on_error / abort_on_error: a finding fails the test (also the CLI runs in tests).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$src/tools/lsan-suppressions.txt:print_suppressions=0"
exclude=()
[ -n "${KNEESIM_SANITIZE_EXCLUDE:-}" ] && exclude=(-E "$KNEESIM_SANITIZE_EXCLUDE")
ctest --test-dir "$build" --output-on-failure -j "$jobs" "${exclude[@]}"
end=$(date +%s)
echo "ci-sanitizers: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
