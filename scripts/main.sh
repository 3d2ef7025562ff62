#!/usr/bin/env bash
# The main job: set up, build, and render facet's built-in default scene (the material grid and
# three glass spheres) to facet.png and facet.exr in the repository root.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
./build/release/facet render --out facet.png
