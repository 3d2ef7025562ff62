#!/usr/bin/env bash
# Prints the CMake flag with which a build other than release reuses the release build's energy
# tables (CMakeLists.txt, FACET_ENERGY_TABLES_FROM): its file when that is newer than everything
# it is made from (the generator and the headers under src/facet), else an empty value (generate).
set -euo pipefail
cd "$(dirname "$0")/.."
tables=build/release/generated/energy_tables_data.cpp
if [ -f "$tables" ] && [ -z "$(find tools/gen_energy_tables.cpp src/facet \( -name '*.h' -o -name gen_energy_tables.cpp \) -newer "$tables" | head -1)" ]; then
  echo "-DFACET_ENERGY_TABLES_FROM=$PWD/$tables"
else
  echo "-DFACET_ENERGY_TABLES_FROM="
fi
