#!/usr/bin/env bash
# Builds the BRDF explorer (docs/explorer.md): facet's BSDF core compiled to WebAssembly with
# Debian's emscripten, from the same sources as the native library, into a static folder.
#   scripts/web.sh            build into build/web/site (any static web server can host it)
#   scripts/web.sh serve      build, then serve it on http://localhost:8765/ (PORT=… to change)
# On a fresh Debian 12 machine `bash scripts/web.sh serve` is the one command: as root it installs
# what is missing (scripts/setup.sh web: emscripten, chromium, …), and it runs the native build
# first when its generated energy tables are not there yet (scripts/build.sh release).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v emcmake >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    bash scripts/setup.sh web
  else
    echo "facet web: emscripten is not installed (as root: bash scripts/setup.sh web)" >&2
    exit 1
  fi
fi
tables=build/release/generated/energy_tables_data.cpp
if [ ! -f "$tables" ]; then
  echo "facet web: no native build yet: scripts/build.sh release (a few minutes) ..." >&2
  if [ "$(id -u)" -eq 0 ]; then bash scripts/setup.sh; fi
  bash scripts/build.sh release
fi
# Debian installs the JavaScript modules emscripten runs (acorn) under /usr/share/nodejs, where
# its own nodejs looks; a node from elsewhere (nodesource) needs to be told.
export NODE_PATH=${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs
mkdir -p build/web
emcmake cmake -S web -B build/web/cmake -G Ninja -DCMAKE_BUILD_TYPE=Release -DFACET_ENERGY_TABLES="$PWD/$tables" >/dev/null
cmake --build build/web/cmake --parallel "$(nproc)"
site=build/web/site
rm -rf "$site.tmp"
mkdir -p "$site.tmp"
cp web/www/* "$site.tmp/"
cp build/web/cmake/facet_explorer.js build/web/cmake/facet_explorer.wasm "$site.tmp/"
# The sphere's environments: facet's own (made from closed forms), and the test data's Radiance
# map where ../shared/data is present (not part of facet; not copied into the repository).
/usr/bin/python3 web/make_environments.py "$site.tmp/env"
if [ -f ../shared/data/env/hall_1024x512.hdr ]; then cp ../shared/data/env/hall_1024x512.hdr "$site.tmp/env/hall.hdr"; fi
# The bake viewer's assets (bake.html): studio.hdr baked by the native facet (64-px faces, 3 s).
if [ -x build/release/facet ]; then
  build/release/facet bake "$site.tmp/env/studio.hdr" --out "$site.tmp/bake" --size 64 --levels 6 --samples 256 -q
fi
rm -rf "$site"
mv "$site.tmp" "$site"
echo "facet web: $site"
if [ "${1:-}" = serve ]; then
  port=${PORT:-8765}
  echo "facet explorer: http://localhost:$port/"
  exec /usr/bin/python3 -m http.server "$port" --bind 127.0.0.1 --directory "$site"
fi
