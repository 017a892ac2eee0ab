#!/usr/bin/env bash
# Installs duet's build and test dependencies from Debian 12's packages. Idempotent:
# packages already present are skipped, so a second run does nothing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libsimbody-dev        # multibody dynamics and contact (3.7)
  libeigen3-dev         # controller, preview-control and IK linear algebra
  liburdfdom-dev        # URDF parsing
  libosmesa6-dev        # offscreen OpenGL rendering
  libcli11-dev          # command-line parsing
  libyaml-cpp-dev       # configuration files
  nlohmann-json3-dev    # JSON output
  libssl-dev            # SHA-256 of the model file in summary.json (OpenSSL EVP)
  libgtest-dev          # unit tests
  libbenchmark-dev      # micro-benchmarks
  libmujoco-dev         # independent engine: tests and duet bench's MuJoCo twin
  libmujoco-samples     # MuJoCo's humanoid.xml, duet bench's calibration
  libqhull-dev          # headers that libmujoco-dev's CMake target names
  libtinyxml-dev libconsole-bridge-dev  # urdfdom's XML parser and logger, linked directly
  libpng-dev            # PNG frames (render)
  libfreetype-dev fonts-dejavu-core  # overlay text (render)
  ffmpeg                # H.264 video encoding and ffprobe (render)
  espeak-ng             # the robot's speech as the video's audio track (render, optional)
  xvfb                  # an X server for duet trial --visualize's test (ctest label visual)
  slurm-wlm munge       # a one-node Slurm for the slurm-labelled tests (scripts/local-slurm.sh)
  # the hardening stage (docs/reliability.md): clang for libFuzzer, whose runtime
  # (libclang_rt.fuzzer) and the sanitizers' come with libclang-rt-14-dev; ccache for rebuilds
  clang libclang-rt-14-dev ccache
  # the study's analyses (python/duet_analysis, ctest label python): Debian's scientific stack
  python3 python3-pandas python3-scipy python3-statsmodels python3-matplotlib python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
