#!/usr/bin/env bash
# Builds emdem and its tests with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-sanitize/ and runs the whole suite there: any report fails the test that made it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
# -O1: a quarter of the compile time of -O3 under the sanitizers; -march=native keeps the
# AVX-512 paths of the Release build in what is checked
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEMDEM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -march=native -fno-math-errno -DNDEBUG" >/dev/null
cmake --build build-sanitize -j"$(nproc)"
# allocator_may_return_null: the tests that ask for impossible memory get bad_alloc, as without
# the sanitizer, instead of the sanitizer's abort
export ASAN_OPTIONS=allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1
# the docs' tools' tests (label tools) are Python run on ordinary sweeps: the plain build runs them
OMP_NUM_THREADS=1 ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE tools "$@"
