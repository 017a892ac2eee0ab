#!/usr/bin/env bash
# ASan + UBSan check (docs/reliability.md): configures build-hardening/ (clang, ASan + UBSan:
# scripts/hardening-configure.sh, the tree scripts/fuzz.sh also uses), builds duet and the unit
# tests, runs `ctest -L unit` and one short coupled trial, and fails on any sanitizer report. UBSan aborts on its first report
# (-fno-sanitize-recover); ASan and LeakSanitizer exit non-zero; both also write to the log,
# which is searched so that a report swallowed by a test's own exit code still fails.
# Suppressions (third-party libraries only, each with its reason): tests/sanitize/*.supp.
# Usage: scripts/sanitize-check.sh [BUILD_DIR]   (default build-hardening)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
hardening_build=${1:-build-hardening}
build=$hardening_build
jobs=${DUET_JOBS:-2}
# shellcheck source=hardening-configure.sh
source scripts/hardening-configure.sh
# The unit-labelled tests and the CLI; the sim/cli suites are the normal build's job.
unit_tests=$(sed -n 's/^duet_test(\(test_[a-z_]*\) LABEL unit.*/\1/p' tests/CMakeLists.txt)
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target duet $unit_tests

log=$(mktemp -d)/sanitize.log
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/tests/sanitize/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"

status=0
ctest --test-dir "$build" -L unit -j"$jobs" --output-on-failure >"$log" 2>&1 || status=$?
tail -n 5 "$log"

out=$(mktemp -d)/trial
"$build/cli/duet" trial --signals HW+SC --duration 2 --out "$out" >>"$log" 2>&1 || {
  echo "sanitize-check: the coupled trial failed (exit $?)"; status=1; }

if grep -nE 'ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY: (Address|Undefined|Leak)' "$log"; then
  echo "sanitize-check: sanitizer report(s) above; full log: $log"
  exit 1
fi
[ "$status" -eq 0 ] || { echo "sanitize-check: FAILED (log: $log)"; exit 1; }
echo "sanitize-check: unit tests and an HW+SC trial ran clean under ASan+UBSan"
