#!/usr/bin/env bash
# Configures and builds facet with CMake + Ninja.
#   scripts/build.sh [release|sanitize]   (default: release; build folder build/<config>)
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-release}
case "$config" in
  release)  flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  # The sanitizers' build is the library and the tests they run: no benchmarks, and clang, which
  # compiles with ASan + UBSan about three times as fast as GCC (docs/testing.md).
  sanitize) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFACET_SANITIZE=ON -DFACET_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER=clang++) ;;
  *) echo "scripts/build.sh: unknown configuration '$config' (release|sanitize)" >&2; exit 2 ;;
esac
# Another configuration reuses the release build's energy tables when they are up to date.
[ "$config" = release ] || flags+=("$(bash scripts/energy-tables-from.sh)")
# ccache when it is installed (scripts/setup.sh installs it): a rebuild of unchanged sources is a
# cache hit; a cold cache builds as without it.
if command -v ccache >/dev/null; then
  flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# A build folder configured with another compiler is started afresh (CMake cannot switch one).
cache="build/$config/CMakeCache.txt"
for f in "${flags[@]}"; do
  case $f in
    -DCMAKE_CXX_COMPILER=*)
      want=$(command -v "${f#*=}" || true)
      have=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$cache" 2>/dev/null || true)
      if [ -f "$cache" ] && [ -n "$want" ] && [ "$(readlink -f "$have")" != "$(readlink -f "$want")" ]; then
        rm -rf "build/$config"
      fi ;;
  esac
done
cmake -S . -B "build/$config" -G Ninja "${flags[@]}" >/dev/null
cmake --build "build/$config" --parallel "$(nproc)"
# The Python module: installed for Debian's /usr/bin/python3 (its platlib, /usr/local/lib/python3.11/
# dist-packages) when we may write there, so that `import facet` works anywhere; otherwise
# PYTHONPATH=build/release/python reaches it (docs/python.md).
if [ "$config" = release ] && [ -f "build/$config/python/facet/__init__.py" ]; then
  dest=$(sed -n 's/^FACET_PYTHON_INSTALL_DIR:PATH=//p' "build/$config/CMakeCache.txt")
  if [ -n "$dest" ] && { [ -w "$dest" ] || [ "$(id -u)" -eq 0 ]; }; then
    cmake --install "build/$config" --component python >/dev/null
  else
    echo "facet build: not installing the Python module into '${dest:-?}' (not writable): use PYTHONPATH=$PWD/build/$config/python" >&2
  fi
fi
# The BRDF explorer's WebAssembly module and page (docs/explorer.md), where emscripten is installed.
if [ "$config" = release ] && command -v emcmake >/dev/null; then
  bash scripts/web.sh >/dev/null
fi
