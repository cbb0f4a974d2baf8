#!/usr/bin/env bash
# Installs the Debian 12 packages patchlight builds and tests with, and only the missing ones,
# so a second run installs nothing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libosd-dev          # OpenSubdiv 3.5: subdivision limit surfaces (Bfr)
  libeigen3-dev       # control nets of any degree, least squares
  libglm-dev          # vector math, camera
  zlib1g-dev          # the PNG writer
  libopenimageio-dev  # TIFF output and image reading, in the patchlight_oiio module
  openimageio-tools   # oiiotool, used to inspect outputs
  libopenexr-dev      # EXR output through OpenEXR itself, in the patchlight_exr module (no OpenImageIO load)
  libtbb-dev          # tiles in parallel
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev  # OpenCASCADE 7.6: STEP/IGES/BREP, in the patchlight_cad module
  occt-misc           # OpenCASCADE's sample parts (/usr/share/opencascade/data), used in docs/cad.md
  libhwy-dev          # Google Highway: SIMD kernels with run-time dispatch (AVX-512/AVX2/SSE)
  libcli11-dev        # command line
  nlohmann-json3-dev  # scene files
  libgtest-dev libgmock-dev libbenchmark-dev
  fonts-dejavu-core   # the font OpenImageIO's render_text uses for labels
  python3 python3-matplotlib  # convergence plots of the normal study; the bad-input runner
  clang libclang-rt-14-dev    # libFuzzer and sanitizer runtimes for make fuzz (clang++ -fsanitize=fuzzer)
  openmpi-bin libopenmpi-dev  # Open MPI: mpirun -np N patchlight render/study, and its ctest cases
  slurmctld slurmd slurm-client munge  # a one-node Slurm on 127.0.0.1 for the samples/cluster test
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "patchlight: installing missing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "patchlight: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
