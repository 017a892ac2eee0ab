#!/bin/bash
# How well this machine's cores run two floating-point jobs at once, which caps what
# `duet sweep --jobs 2` can gain. On the shared 2-core CI host it has given 1.4x for the
# throughput-bound pair (2x for a latency-bound loop) on one day and 2.0x for both on another
# (2026-12-13, when the sweep gained 1.9x). Prints both. Needs g++.
set -euo pipefail
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/fp.cpp" <<'CPP'
#include <cstdio>
#include <cstdlib>
int main(int argc, char** argv) {
  const int lanes = std::atoi(argv[1]);  // independent chains: 1 = latency-bound, 16 = throughput-bound
  double a[16];
  for (int k = 0; k < 16; ++k) a[k] = 1 + k * 1e-3;
  const long n = 1600000000L / lanes;
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < lanes; ++k) a[k] = a[k] * 1.0000001 + 1e-9;
  double s = 0;
  for (int k = 0; k < 16; ++k) s += a[k];
  std::printf("%f\n", s);
}
CPP
g++ -O2 -o "$dir/fp" "$dir/fp.cpp"
for lanes in 1 16; do
  t0=$(date +%s.%N); "$dir/fp" $lanes > /dev/null; t1=$(date +%s.%N)
  "$dir/fp" $lanes > /dev/null & "$dir/fp" $lanes > /dev/null; wait; t2=$(date +%s.%N)
  awk -v l="$lanes" -v a="$t0" -v b="$t1" -v c="$t2" \
    'BEGIN { printf "%s chain(s): two jobs at once give %.2fx the throughput of one\n", l, 2 * (b - a) / (c - b) }'
done
