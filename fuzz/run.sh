#!/usr/bin/env bash
# Builds the fuzz harnesses (fuzz/CMakeLists.txt, clang + libFuzzer + ASan/UBSan), writes their
# seed corpora (make_corpus.py) and runs each harness for FUZZ_TIME seconds, FUZZ_JOBS at once.
# Fails when a harness reports a crash, leak, timeout, out-of-memory or sanitizer error; the
# input that caused it is left in <build>/artifacts/<harness>/ (see doc/fuzzing.md).
#   fuzz/run.sh BUILD_DIR SHARED_DIR MSG_INCLUDE_DIR [HARNESS...]
# Environment: FUZZ_TIME (s per harness, 60), FUZZ_JOBS (harnesses at once, 2),
# FUZZ_RUNS (stop after this many executions instead, 0 = no limit), FUZZ_RSS_MB (2048),
# FUZZ_TIMEOUT (s per input, 10), FUZZ_BUILD_JOBS (2), FUZZ_SEED (libFuzzer's -seed; 0 = a new
# random seed each run; with a fixed seed and an empty corpus a run replays the same inputs).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?build dir}; shared=${2:?shared dir}; msg_include=${3:?generated message include dir}
shift 3
all=(pcd pointcloud2 model grasps_json camera_pose scene_json gripper_yaml robot)
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=("${all[@]}")
time_s=${FUZZ_TIME:-60}; jobs=${FUZZ_JOBS:-2}; runs=${FUZZ_RUNS:-0}

mkdir -p "$build"
cmake -S "$root/fuzz" -B "$build/cmake" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DHAF_MSG_INCLUDE_DIR="$msg_include" > "$build/configure.log" 2>&1 \
  || { tail -n 30 "$build/configure.log"; echo "fuzz: configure failed ($build/configure.log)"; exit 1; }
targets=(); for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
nice -n 10 cmake --build "$build/cmake" -j "${FUZZ_BUILD_JOBS:-2}" --target "${targets[@]}" > "$build/build.log" 2>&1 \
  || { grep -m 20 -E "error|Error" "$build/build.log"; echo "fuzz: build failed ($build/build.log)"; exit 1; }

rm -rf "$build/seeds"
/usr/bin/python3 "$root/fuzz/make_corpus.py" --root "$root" --shared "$shared" --out "$build/seeds" > /dev/null || exit 1

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
run_one() {
  local h=$1
  mkdir -p "$build/corpus/$h" "$build/artifacts/$h" "$build/logs"
  nice -n 10 "$build/cmake/fuzz_$h" "$build/corpus/$h" "$build/seeds/$h" \
    -max_total_time="$time_s" -runs="$([ "$runs" -gt 0 ] && echo "$runs" || echo -1)" \
    -rss_limit_mb="${FUZZ_RSS_MB:-2048}" -timeout="${FUZZ_TIMEOUT:-10}" -print_final_stats=1 -detect_leaks=1 -seed="${FUZZ_SEED:-0}" \
    -artifact_prefix="$build/artifacts/$h/" > "$build/logs/$h.log" 2>&1
  echo $? > "$build/logs/$h.rc"
}
pids=()
for h in "${harnesses[@]}"; do
  run_one "$h" &
  pids+=($!)
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
done
wait

status=0
printf '%-13s %12s %8s %8s  %s\n' harness executions "time[s]" corpus result
for h in "${harnesses[@]}"; do
  log=$build/logs/$h.log
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  secs=$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$log" | grep -oE '[0-9]+ second' | grep -oE '^[0-9]+' | tail -n 1)
  rc=$(cat "$build/logs/$h.rc" 2>/dev/null || echo 1)
  result=ok
  if [ "$rc" != 0 ] || grep -qE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error:|SUMMARY: ' "$log"; then
    result="FAILED (exit $rc, log $log, input in $build/artifacts/$h/)"
    status=1
  fi
  printf '%-13s %12s %8s %8s  %s\n' "$h" "${execs:-?}" "${secs:-?}" "$(ls "$build/corpus/$h" | wc -l)" "$result"
done
exit $status
