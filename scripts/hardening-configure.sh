# Sourced by scripts/sanitize-check.sh and scripts/fuzz.sh: configures the one instrumented tree
# both use, so that duet's libraries are compiled once for the unit tests, the coupled trial and
# the fuzz harnesses (docs/reliability.md).
#   clang++ with -DDUET_FUZZ=ON: libFuzzer coverage (fuzzer-no-link) plus ASan and UBSan on every
#   duet object; executables other than the harnesses run normally (the sanitizer runtime
#   provides the coverage hooks).
#   -O1 -g1: the optimisation ASan's documentation recommends, and line tables for reports.
# In: $hardening_build (the folder). Out: the configured tree.
launcher=()
# ccache hits across clones and worktrees when paths are taken relative to the checkout.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$hardening_build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DDUET_FUZZ=ON -DDUET_SANITIZE=address,undefined \
      "${launcher[@]}" >/dev/null
