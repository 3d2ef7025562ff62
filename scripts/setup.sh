#!/usr/bin/env bash
# Installs the Debian 12 packages facet needs to build, test and benchmark. Idempotent: when every
# package is already installed it only asks dpkg and returns (well under a second).
#   scripts/setup.sh        the build, the tests and the benchmarks
#   scripts/setup.sh fuzz   and clang with libFuzzer (tests/fuzz, scripts/fuzz.sh)
#   scripts/setup.sh web    and emscripten, chromium and python3-websocket: the WebAssembly
#                           explorer (scripts/web.sh) and its browser test (tests/web)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config  # toolchain
  ccache                                        # a compiler cache (scripts/build.sh uses it when present)
  libfmt-dev libcli11-dev nlohmann-json3-dev    # library and CLI
  libcairo2-dev fonts-dejavu-core               # plots: Cairo, and a font for their text
  libembree-dev libtbb-dev libopenexr-dev libstb-dev libpng-dev libjpeg-dev libtinygltf-dev  # renderer: Embree 3, oneTBB, EXR, PNG writing (stb), PNG/JPEG reading (libpng, libjpeg-turbo)
  libgtest-dev libbenchmark-dev               # tests and benchmarks
  libceres-dev                                # facet fit: Ceres Solver
  python3                                       # the independent reference and CLI tests
  python3-dev pybind11-dev python3-numpy        # the Python module (python/), for Debian's /usr/bin/python3
  python3-pytest python3-nbconvert python3-ipykernel python3-matplotlib python3-pip  # its tests, the tour notebook, pip install .
  python3-pil                                   # the docs-images test reads PNGs
  glslang-tools                                 # the bake test compiles shaders/facet_ibl.glsl (GLSL ES 3.00)
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri  # and runs it: OpenGL ES 3 on Mesa llvmpipe, surfaceless EGL
  libopengl-dev libgl-dev                       # .brdf files: their GLSL as desktop OpenGL 4.3 compute shaders (same llvmpipe)
  libopenmpi-dev openmpi-bin                    # mpirun facet render: one render over many processes (docs/distributed.md)
)

if [ "${1:-}" = fuzz ]; then
  packages+=(clang libclang-rt-14-dev)
fi
if [ "${1:-}" = web ]; then
  packages+=(emscripten chromium python3-websocket)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "facet setup: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "facet setup: missing packages and not root; run as root or install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
