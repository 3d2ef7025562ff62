#!/usr/bin/env bash
# Set up, build and run the whole test suite through CTest.
#   scripts/test.sh             release build
#   scripts/test.sh sanitize    ASan + UBSan build (slower)
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-release}
# The packages, those of the explorer's browser test, and for the sanitizers' build clang.
if [ "$config" = sanitize ]; then bash scripts/setup.sh fuzz; else bash scripts/setup.sh web; fi
bash scripts/build.sh "$config"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
ctest --test-dir "build/$config" --output-on-failure --parallel "$(nproc)"
