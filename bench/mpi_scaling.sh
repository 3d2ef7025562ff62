#!/usr/bin/env bash
# Strong scaling of one render over processes (docs/distributed.md): the built-in default scene at
# its 800 x 450, SPP samples per pixel (default 64), as 1 process x 1 thread, 1 process x 2
# threads and 2 ranks x 1 thread (mpirun), each checked bit-identical to the first; then the
# checkpoint's size and write time. Run on an otherwise idle machine.
#   bench/mpi_scaling.sh [FACET] [SPP]
set -euo pipefail
facet=${1:-build/release/facet}
spp=${2:-64}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() {  # label, then the command; prints the wall time
  local label=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$tmp/out.txt" 2>&1
  t1=$(date +%s.%N)
  printf '%-28s %7.2f s  %s\n' "$label" "$(echo "$t1 - $t0" | bc)" "$(sha1sum "$tmp/img.pfm" | cut -c1-12)"
}
run "1 process x 1 thread" "$facet" render --spp "$spp" -j 1 --out "$tmp/img.pfm" -q
run "1 process x 2 threads" "$facet" render --spp "$spp" -j 2 --out "$tmp/img.pfm" -q
run "2 ranks x 1 thread" mpirun --oversubscribe -n 2 "$facet" render --spp "$spp" -j 1 --out "$tmp/img.pfm" -q
run "mpirun -n 1 (startup)" mpirun -n 1 "$facet" render --spp 1 --width 16 --height 16 --out "$tmp/tiny.pfm" -q
"$facet" render --spp "$spp" --out "$tmp/img.pfm" --checkpoint "$tmp/ck" --checkpoint-passes 1 --checkpoint-every 1e9 | tail -1
ls -l "$tmp/ck" | awk '{printf "checkpoint: %d bytes\n", $5}'
