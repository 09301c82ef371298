#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang in build/fuzz and runs each for a bounded
# time on a COPY of its corpus (fuzz/corpus/<target>), so the committed corpus is never
# changed. Prints one line per target (name, runs, crashes) and exits non-zero on any
# crash, timeout (> 2 s per input), leak, sanitizer report or out-of-memory (> 2048 MB),
# printing where the offending input was saved.
#
#   tools/scripts/run_fuzzers.sh [--seconds N] [--parallel P] [--no-build]
#                                [--corpus-out DIR] [target ...]
#
#   --seconds N       fuzzing time per target (default 30)
#   --parallel P      targets run at the same time (default 1; the CI machine has 2 cores)
#   --no-build        use the binaries already in build/fuzz/bin
#   --corpus-out DIR  keep each target's grown corpus in DIR/<target>; to add what is new
#                     to the committed seeds (keep them small):
#                       build/fuzz/bin/<target> -merge=1 fuzz/corpus/<target> DIR/<target>
#   target ...        a subset of the targets (default: all)
#
# Saved inputs go to build/fuzz/artifacts/<target>/. To reproduce one:
#   build/fuzz/bin/<target> build/fuzz/artifacts/<target>/crash-...
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$repo/build/fuzz"
seconds=30
parallel=1
do_build=1
corpus_out=""
targets=()
all_targets=(fuzz_npy fuzz_map_server_yaml fuzz_pgm fuzz_png fuzz_movingai_map
             fuzz_movingai_3dmap fuzz_movingai_scen fuzz_scan_file fuzz_config fuzz_carmen
             fuzz_vehicle_sample)

while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --parallel) parallel="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --corpus-out) corpus_out="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    -*) echo "run_fuzzers.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -eq 0 ]] && targets=("${all_targets[@]}")
if ! [[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]]; then
  echo "run_fuzzers.sh: --seconds must be a positive integer, got '$seconds'" >&2; exit 2
fi
if ! [[ "$parallel" =~ ^[0-9]+$ && "$parallel" -ge 1 ]]; then
  echo "run_fuzzers.sh: --parallel must be a positive integer, got '$parallel'" >&2; exit 2
fi

if [[ $do_build -eq 1 ]]; then
  command -v clang++ >/dev/null || { echo "run_fuzzers.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
  CC=clang CXX=clang++ cmake -S "$repo" -B "$build" -DADIT_BUILD_FUZZERS=ON -DADIT_BUILD_TESTS=OFF \
    -DADIT_BUILD_BENCHMARKS=OFF -DADIT_WITH_DDS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" -j2 --target adit_fuzzers
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/adit_run_fuzzers_XXXXXX")"
trap 'rm -rf "$work"' EXIT

dict_of() {
  local t="$1" d="$repo/fuzz/dict/$1.dict"
  [[ "$t" == fuzz_movingai_* ]] && d="$repo/fuzz/dict/fuzz_movingai.dict"
  [[ -f "$d" ]] && echo "$d"
  return 0
}

run_one() {
  local t="$1" bin="$build/bin/$1" dir="$work/$1"
  mkdir -p "$dir/corpus" "$dir/artifacts" "$dir/tmp"
  if [[ ! -x "$bin" ]]; then echo "missing binary $bin" >"$dir/log"; echo 127 >"$dir/rc"; return; fi
  [[ -d "$repo/fuzz/corpus/$t" ]] && cp -r "$repo/fuzz/corpus/$t/." "$dir/corpus/"
  local dict; dict="$(dict_of "$t")"
  local rc=0
  TMPDIR="$dir/tmp" "$bin" -max_total_time="$seconds" -timeout=2 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" ${dict:+-dict="$dict"} \
    "$dir/corpus" >"$dir/log" 2>&1 || rc=$?
  echo "$rc" >"$dir/rc"
}

running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [[ $running -ge $parallel ]]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

failed=0
printf '%-24s %12s %8s %10s %s\n' target runs crashes corpus_in/out status
for t in "${targets[@]}"; do
  dir="$work/$t"
  rc="$(cat "$dir/rc" 2>/dev/null || echo 127)"
  runs="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$dir/log" | tail -1 | awk '{print $2}')"
  [[ -z "$runs" ]] && runs="$(grep -oE '^#[0-9]+' "$dir/log" | tail -1 | tr -d '#')"
  found=( $(ls "$dir/artifacts" 2>/dev/null | grep -E '^(crash|leak|timeout|oom)-' || true) )
  crashes=${#found[@]}
  seeds_in="$(ls "$repo/fuzz/corpus/$t" 2>/dev/null | wc -l)"
  seeds_out="$(ls "$dir/corpus" 2>/dev/null | wc -l)"
  status=ok
  if [[ "$rc" != 0 || $crashes -gt 0 ]]; then
    status="FAILED (exit $rc)"
    failed=1
    mkdir -p "$build/artifacts/$t"
    for f in "${found[@]}"; do cp "$dir/artifacts/$f" "$build/artifacts/$t/"; done
    cp "$dir/log" "$build/artifacts/$t/log.txt"
  fi
  if [[ -n "$corpus_out" ]]; then
    mkdir -p "$corpus_out/$t" && cp -r "$dir/corpus/." "$corpus_out/$t/"
  fi
  printf '%-24s %12s %8s %10s %s\n' "$t" "${runs:-?}" "$crashes" "$seeds_in/$seeds_out" "$status"
  if [[ "$status" != ok ]]; then
    for f in "${found[@]}"; do echo "  input: $build/artifacts/$t/$f"; done
    echo "  log:   $build/artifacts/$t/log.txt"
    grep -E 'ERROR: |SUMMARY: |runtime error|Test unit written|==[0-9]+==' "$dir/log" | head -8 | sed 's/^/    /'
  fi
done
exit $failed
