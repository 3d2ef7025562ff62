#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/, clang + ASan + UBSan, build/fuzz) and runs them.
#   scripts/fuzz.sh NAME SECONDS   one harness for SECONDS; its corpus grows in build/fuzz/corpus/NAME
#                                  and crashes land in build/fuzz/findings/NAME
#   scripts/fuzz.sh smoke [RUNS]   every harness, RUNS executions each (default 3000) from its seeds
#                                  (what CI runs: a regression is caught, minutes in total)
#   scripts/fuzz.sh campaign SECONDS RUNS [NAME...]
#                                  each harness (all by default) until RUNS executions or SECONDS,
#                                  whichever comes first, inputs cut at 64 KB; one Markdown table row
#                                  each (executions, edges, features, peak RSS, findings), the whole
#                                  log in build/fuzz/campaign/NAME.log
#   scripts/fuzz.sh list           the harness names
set -euo pipefail
cd "$(dirname "$0")/.."
names=(scene_json gltf obj image hdr exr pfm merl csv material render brdf rgl)
[ "${1:-}" = list ] && { printf '%s\n' "${names[@]}"; exit 0; }
[ $# -ge 1 ] || { sed -n '2,8p' "$0" >&2; exit 2; }

bash scripts/setup.sh fuzz
build=build/fuzz
if [ ! -f "$build/build.ninja" ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DFACET_FUZZ=ON -DFACET_BUILD_TESTS=OFF -DFACET_BUILD_BENCH=OFF "$(bash scripts/energy-tables-from.sh)" "${launcher[@]}" >/dev/null
fi
# FACET_FUZZ_PREBUILT=1: run the harnesses as built (a long campaign while the sources change).
[ -n "${FACET_FUZZ_PREBUILT:-}" ] || cmake --build "$build" --parallel "$(nproc)" >/dev/null

# Seeds: generated ones, the repository's scenes, and small files from ../shared/data where present.
# Each run writes its own seed folder (two campaigns may run side by side), removed at exit.
seeds=$(mktemp -d "$build/seeds.XXXXXX")
trap 'rm -rf "$seeds"' EXIT
/usr/bin/python3 tests/fuzz/make_seeds.py "$seeds"
cp scenes/*.json "$seeds/scene_json/"
cp scenes/*.json "$seeds/render/"
mkdir -p "$seeds/brdf"
cp tests/data/brdf/*.brdf "$seeds/brdf/"
if [ -d ../shared/data ]; then
  find ../shared/data -name '*.glb' -size -1024k -exec cp {} "$seeds/gltf/" \;
  find ../shared/data -name '*.gltf' -size -256k -exec cp {} "$seeds/gltf/" \;
  find ../shared/data -name '*.brdf' -exec cp {} "$seeds/brdf/" \;
  find ../shared/data \( -name '*.png' -o -name '*.jpg' -o -name '*.jpeg' \) -size -128k -exec cp {} "$seeds/image/" \;
fi
mkdir -p "$seeds/exr"
ASAN_OPTIONS=detect_leaks=0 "$build/facet" render --width 6 --height 4 --spp 1 -o "$seeds/exr/small.exr" >/dev/null 2>&1 \
  || echo "scripts/fuzz.sh: could not render the EXR seed" >&2

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
flags_for() {
  case $1 in
    scene_json|gltf|material|render) echo "-dict=tests/fuzz/json.dict" ;;
    obj) echo "-dict=tests/fuzz/obj.dict" ;;
  esac
}
max_len_for() {
  case $1 in gltf|image) echo 1048576 ;; *) echo 65536 ;; esac
}

run() {  # name, extra libFuzzer flags...
  local name=$1; shift
  mkdir -p "$build/corpus/$name" "$build/findings/$name"
  "$build/tests/fuzz/fuzz_$name" -rss_limit_mb=2048 -timeout=10 -max_len="$(max_len_for "$name")" \
    -artifact_prefix="$build/findings/$name/" -print_final_stats=1 $(flags_for "$name") "$@" \
    "$build/corpus/$name" "$seeds/$name"
}

if [ "$1" = smoke ]; then
  runs=${2:-3000}
  for n in "${names[@]}"; do
    printf 'fuzz smoke %-11s ' "$n"
    start=$SECONDS
    n_runs=$runs
    [ "$n" = merl ] && n_runs=$((runs / 20 + 1))  # a whole table per overlaid input: 0.2 s each
    if ! out=$(run "$n" -runs="$n_runs" 2>&1); then
      echo "FAILED"; echo "$out" | tail -40; exit 1
    fi
    printf '%s executions in %d s: ok\n' "$(echo "$out" | sed -n 's/^stat::number_of_executed_units: *//p')" $((SECONDS - start))
  done
  exit 0
fi
if [ "$1" = campaign ]; then
  seconds=${2:?seconds} runs=${3:?runs}
  shift 3
  [ $# -gt 0 ] || set -- "${names[@]}"
  mkdir -p "$build/campaign"
  echo "| harness | executions | seconds | cov | ft | peak RSS (MB) | findings |"
  for n in "$@"; do
    log=$build/campaign/$n.log
    start=$SECONDS
    status=0
    run "$n" -max_total_time="$seconds" -runs="$runs" -max_len=65536 >"$log" 2>&1 || status=$?
    done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)
    findings=$(find "$build/findings/$n" -type f | wc -l || true)
    [ "$status" -eq 0 ] || findings="$findings (exit $status)"
    printf '| %s | %s | %d | %s | %s | %s | %s |\n' "$n" \
      "$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")" $((SECONDS - start)) \
      "$(echo "$done_line" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')" "$(echo "$done_line" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')" \
      "$(sed -n 's/^stat::peak_rss_mb: *//p' "$log")" "$findings"
  done
  exit 0
fi
name=$1 seconds=${2:?seconds}
[[ " ${names[*]} " == *" $name "* ]] || { echo "scripts/fuzz.sh: unknown harness '$name' (scripts/fuzz.sh list)" >&2; exit 2; }
run "$name" -max_total_time="$seconds"
