#!/usr/bin/env bash
# Builds duet's libFuzzer harnesses (tests/fuzz/, in the instrumented tree build-hardening/ that
# scripts/hardening-configure.sh configures)
# and runs each for SECONDS (default 20) from its seed corpus, tests/fuzz/corpus/<name>/.
# Fails if any harness finds a crash, an escaped exception other than duet::InputError, a
# sanitizer report (ASan + UBSan), or an input that takes longer than 2 s (a hang).
# New inputs the run finds go to a scratch corpus, not the repository's; a crashing input is
# written to build-hardening/findings/<name>/ and named in the output.
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]     (default: every harness)
# Env:   DUET_FUZZ_BUILD (build-hardening), DUET_JOBS (2), DUET_FUZZ_NICE (0: nice level of the runs)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
build=${DUET_FUZZ_BUILD:-build-hardening}
jobs=${DUET_JOBS:-2}
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(urdf config footsteps grid sweep_json metrics_json)

hardening_build=$build
# shellcheck source=hardening-configure.sh
source scripts/hardening-configure.sh
cmake --build "$build" -j"$jobs" --target "${harnesses[@]/#/fuzz_}"

# Leaks are reported by the readers' own tests under scripts/sanitize-check.sh; here an input
# that leaks would stop the run without a crash to fix in the parser, so leak checks stay off.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=()
for h in "${harnesses[@]}"; do
  findings="$build/findings/$h"
  mkdir -p "$findings" "$scratch/$h"
  log="$build/findings/$h.log"
  echo "fuzz.sh: $h for ${seconds}s"
  # -timeout 2: an input slower than 2 s is a hang (the harness contract); -rss_limit_mb: a
  # reader that balloons on a small input is a finding too (2 GiB: far above any real file's).
  if nice -n "${DUET_FUZZ_NICE:-0}" "$build/tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=2 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
       "$scratch/$h" "tests/fuzz/corpus/$h" >"$log" 2>&1; then
    grep -E '^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss' "$log" | tr '\n' ' '; echo
  else
    echo "fuzz.sh: $h FAILED (log $log):"; grep -E 'ERROR|runtime error|terminate|Test unit written' "$log" | head -5
    failed+=("$h")
  fi
done
echo "fuzz: $(( ${#harnesses[@]} - ${#failed[@]} )) passed, ${#failed[@]} failed"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]}"
  exit 1
fi
