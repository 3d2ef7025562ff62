#!/usr/bin/env bash
# Regenerates the committed pictures of the docs from the commands that make them:
#   scripts/make-docs-images.sh            docs/plots/*.png (docs/plots/commands.txt; seconds)
#   scripts/make-docs-images.sh --renders  and the renders of the README and docs/images (minutes)
#   scripts/make-docs-images.sh --readme   and the README's `facet verify` excerpt (about 2 minutes)
# tests/cli/test_docs_images.py fails when a committed plot differs from what its command makes;
# tests/analysis/verify_test.cpp when the README's verify excerpt does.
set -euo pipefail
cd "$(dirname "$0")/.."
facet=${FACET:-build/release/facet}
[ -x "$facet" ] || { echo "make-docs-images: build first (bash scripts/build.sh)" >&2; exit 2; }
while IFS= read -r line; do
  case "$line" in ''|'#'*) continue ;; esac
  picture=${line%%[[:space:]]*}
  args=${line#"$picture"}
  args=${args//\{shared\}/../shared/data}  # the shared test data beside the project
  echo "docs/plots/$picture:$args" >&2
  eval "\"$facet\" $args --out \"docs/plots/$picture\"" >/dev/null
done < docs/plots/commands.txt
if [ "${1:-}" = --renders ]; then
  "$facet" render --quiet --out docs/images/facet.png           # the README's picture (the main job's render)
  "$facet" render scenes/cornell.json --quiet --out docs/images/cornell.png
  "$facet" render scenes/lights.json --quiet --out docs/images/lights.png
  "$facet" render scenes/openpbr.json --quiet --out docs/images/openpbr.png   # the OpenPBR material ball row
  # Shadow caustics off and on (the default, delta), side by side.
  "$facet" render scenes/caustics.json --shadow-caustics off --quiet --out docs/images/caustics-off.png
  "$facet" render scenes/caustics.json --quiet --out docs/images/caustics-on.png
  /usr/bin/python3 -c "
from PIL import Image
a, b = Image.open('docs/images/caustics-off.png'), Image.open('docs/images/caustics-on.png')
c = Image.new('RGB', (2 * a.width + 8, a.height), (255, 255, 255)); c.paste(a, (0, 0)); c.paste(b, (a.width + 8, 0))
c.save('docs/images/shadow-caustics.png')"
  rm -f docs/images/caustics-off.* docs/images/caustics-on.*
  rm -f docs/images/facet.exr docs/images/cornell.exr docs/images/lights.exr docs/images/openpbr.exr
fi
if [ "${1:-}" = --readme ]; then
  out=$(mktemp)
  "$facet" verify --quiet > "$out" || { echo "make-docs-images: facet verify failed; README left as it is" >&2; rm -f "$out"; exit 1; }
  /usr/bin/python3 scripts/update_readme_verify.py README.md "$out"
  rm -f "$out"
fi
