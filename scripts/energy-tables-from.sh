#!/usr/bin/env bash
# Prints the CMake flag with which a build other than release reuses the release build's energy
# tables (CMakeLists.txt, FACET_ENERGY_TABLES_FROM): its file when that is newer than everything
# it is made from — the generator and the headers it includes (ninja's record of the release
# build's dependencies; every header under src/facet where that record is not there) — else an
# empty value (generate).
set -euo pipefail
cd "$(dirname "$0")/.."
tables=build/release/generated/energy_tables_data.cpp
sources=$(ninja -C build/release -t deps CMakeFiles/gen_energy_tables.dir/tools/gen_energy_tables.cpp.o 2>/dev/null \
  | sed -n "s|^ *\($PWD/src/.*\.h\)$|\1|p" || true)
[ -n "$sources" ] || sources=$(find src/facet -name '*.h')
if [ -f "$tables" ] && [ -z "$(find tools/gen_energy_tables.cpp $sources -newer "$tables" | head -1)" ]; then
  echo "-DFACET_ENERGY_TABLES_FROM=$PWD/$tables"
else
  echo "-DFACET_ENERGY_TABLES_FROM="
fi
