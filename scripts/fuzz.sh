#!/usr/bin/env bash
# Fuzzes the readers with libFuzzer (clang; fuzz/): case files, STL, particle CSV, LAMMPS data,
# size distributions and checkpoints. Builds build-fuzz/ with AddressSanitizer and
# UndefinedBehaviorSanitizer, then runs each target SECONDS seconds (default 10) from the kept
# corpus fuzz/corpus/NAME (and, as seeds, the shipped cases and pack inputs). A crash, a hang,
# an allocation beyond the limit or a sanitizer report stops with the reproducer in
# build-fuzz/findings/NAME/; `fuzz/...` inputs found new go to build-fuzz/found/NAME/.
# Usage: scripts/fuzz.sh [SECONDS [TARGET ...]]
#   e.g. scripts/fuzz.sh 600 checkpoint   (a long run of one target)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(case stl particle_csv lammps_data psd checkpoint)
scripts/bootstrap.sh clang libclang-rt-14-dev
CXX=clang++ cmake -S . -B build-fuzz -DEMDEM_FUZZ=ON -DEMDEM_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -march=native -fno-math-errno -DNDEBUG" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target emdem "${targets[@]/#/fuzz_}"
# the case fuzzer's dictionary: every declared key, table name and allowed value
build-fuzz/emdem keys | grep -o '`[^`]*`' | tr -d '`' | sort -u | sed 's/["\\]/\\&/g; s/.*/"&"/' > build-fuzz/case.dict
printf '"[["\n"]]"\n" = "\n" mm"\n" um"\n" GPa"\n" m/s"\n" kg/m^3"\n" ohm m"\n" deg/s"\n" ms"\n" us"\n' >> build-fuzz/case.dict
export ASAN_OPTIONS=allocator_may_return_null=0:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
export OMP_NUM_THREADS=1  # one target at a time, each on one core
for t in "${targets[@]}"; do
  seeds=(fuzz/corpus/"$t")
  maxlen=4096
  extra=()
  case "$t" in
    # the shipped cases as seeds, but for the Voro-Pack one (seconds an input under the sanitizers)
    case) rm -rf build-fuzz/seeds && mkdir -p build-fuzz/seeds && cp cases/*.toml cases/*/*.toml build-fuzz/seeds/
          rm build-fuzz/seeds/grain_crush_fsd.toml
          seeds+=(build-fuzz/seeds); maxlen=16384; extra=(-dict=build-fuzz/case.dict) ;;
    psd) seeds+=(cases/pack) ;;
    checkpoint) maxlen=32768 ;;
  esac
  mkdir -p build-fuzz/found/"$t" build-fuzz/findings/"$t"
  echo "fuzz: $t for $seconds s"
  # -rss_limit_mb: the readers refuse work beyond the machine's memory before allocating, so
  # an input that makes one grow past 2 GB is a finding; -timeout: one input in 10 s is a hang
  rc=0
  build-fuzz/fuzz/fuzz_"$t" build-fuzz/found/"$t" "${seeds[@]}" "${extra[@]}" -max_total_time="$seconds" \
    -max_len="$maxlen" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix=build-fuzz/findings/"$t"/ > build-fuzz/"$t".log 2>&1 || rc=$?
  grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|SUMMARY)" build-fuzz/"$t".log || true
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A build-fuzz/findings/"$t")" ]; then
    grep -E "==[0-9]+==|ERROR|runtime error" build-fuzz/"$t".log | head -5 >&2 || true
    echo "fuzz: $t failed (exit $rc); reproducer in build-fuzz/findings/$t/, log build-fuzz/$t.log" >&2
    exit 1
  fi
done
