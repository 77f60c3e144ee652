#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UBSan) in build-fuzz/ and runs each
# for a while on a copy of its seed corpus. Exits non-zero if any target found a crash, a
# sanitizer report, a hang or a memory blow-up. See docs/fuzzing.md.
#
#   scripts/fuzz.sh [--seconds N] [--target NAME]... [--skip NAME]... [--jobs J] [--no-build]
set -euo pipefail

usage() {
  cat <<'USAGE'
usage: scripts/fuzz.sh [--seconds N] [--target NAME]... [--skip NAME]... [--jobs J] [--no-build]
  --seconds N   run each target for N seconds (default 60)
  --target NAME run only this target (repeatable): problem, hand_sidecar, hand_urdf,
                solution, mesh, session
  --skip NAME   leave this target out (repeatable)
  --jobs J      targets run at the same time (default 2)
  --no-build    run what build-fuzz/ already holds
Environment: PREHENSILE_FUZZ_BUILD_JOBS (compile jobs, default 2),
             PREHENSILE_FUZZ_ARGS (extra libFuzzer flags for every target).
USAGE
}

seconds=60
jobs=2
build=1
targets=()
skip=()
while (($#)); do
  case "$1" in
    --seconds) seconds="${2:?--seconds needs a value}"; shift 2 ;;
    --seconds=*) seconds="${1#*=}"; shift ;;
    --target) targets+=("${2:?--target needs a name}"); shift 2 ;;
    --target=*) targets+=("${1#*=}"); shift ;;
    --skip) skip+=("${2:?--skip needs a name}"); shift 2 ;;
    --skip=*) skip+=("${1#*=}"); shift ;;
    --jobs) jobs="${2:?--jobs needs a value}"; shift 2 ;;
    --jobs=*) jobs="${1#*=}"; shift ;;
    --no-build) build=0; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if ! [[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]]; then
  echo "fuzz.sh: --seconds expects a positive integer, got '$seconds'" >&2
  exit 2
fi
if ! [[ "$jobs" =~ ^[0-9]+$ && "$jobs" -ge 1 ]]; then
  echo "fuzz.sh: --jobs expects a positive integer, got '$jobs'" >&2
  exit 2
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/build-fuzz"
all_targets=(problem hand_sidecar hand_urdf solution mesh session)
if ((${#targets[@]} == 0)); then targets=("${all_targets[@]}"); fi
for t in "${targets[@]}" "${skip[@]}"; do
  if [[ ! " ${all_targets[*]} " =~ " $t " ]]; then
    echo "fuzz.sh: unknown target '$t' (known: ${all_targets[*]})" >&2
    exit 2
  fi
done
kept=()
for t in "${targets[@]}"; do
  if [[ ! " ${skip[*]} " =~ " $t " ]]; then kept+=("$t"); fi
done
targets=("${kept[@]}")
if ((${#targets[@]} == 0)); then
  echo "fuzz.sh: no target left to run" >&2
  exit 2
fi

# Fixed per-input and memory limits, so that a hang or a blow-up is a finding, not a stall.
rss_limit_mb=2048
timeout_s=10

if ((build)); then
  command -v clang++ >/dev/null || {
    echo "fuzz.sh: clang++ not found; run PREHENSILE_WITH_FUZZ=1 scripts/install-deps.sh" >&2
    exit 2
  }
  mkdir -p "$out"
  # -O1 without NDEBUG: asserts (ours and Eigen's bounds checks) stay on. Line tables only: stack
  # traces keep their files and lines, at a fraction of full debug information's compile time.
  CC=clang CXX=clang++ cmake -S "$root" -B "$out" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DPREHENSILE_BUILD_FUZZ=ON -DPREHENSILE_BUILD_TESTS=OFF \
    -DPREHENSILE_BUILD_BENCH=OFF -DPREHENSILE_BUILD_GUI=OFF >"$out/configure.log" 2>&1 || {
    cat "$out/configure.log" >&2
    exit 2
  }
  build_targets=()
  for t in "${targets[@]}"; do
    # The session target exists only when Qt 6 Core was found.
    if [[ "$t" == session ]] && ! grep -q "fuzz_session" "$out/build.ninja"; then continue; fi
    build_targets+=("fuzz_$t")
  done
  echo "fuzz.sh: building ${build_targets[*]}"
  cmake --build "$out" -j "${PREHENSILE_FUZZ_BUILD_JOBS:-2}" --target "${build_targets[@]}"
fi

mkdir -p "$out/logs" "$out/work" "$out/crashes" "$out/tmp"
# Scratch files of the targets (and any a crash leaves behind) stay inside build-fuzz/.
export TMPDIR="$out/tmp"
# Leaks inside system libraries we cannot fix are listed there (see the file).
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

run_target() {
  local t="$1" bin="$out/fuzz/fuzz_$1"
  local work="$out/work/$t" crashes="$out/crashes/$t" log="$out/logs/$t.log"
  rm -rf "$work"
  mkdir -p "$work" "$crashes"
  cp -R "$root/fuzz/corpus/$t/." "$work/"
  touch "$out/logs/$t.start"  # crashes newer than this are this run's
  local dict=()
  if [[ -f "$root/fuzz/dict/$t.dict" ]]; then dict=(-dict="$root/fuzz/dict/$t.dict"); fi
  local rc=0
  # shellcheck disable=SC2086
  nice -n 19 "$bin" "$work" "${dict[@]}" -max_total_time="$seconds" \
    -rss_limit_mb="$rss_limit_mb" -timeout="$timeout_s" -artifact_prefix="$crashes/" \
    -print_final_stats=1 ${PREHENSILE_FUZZ_ARGS:-} >"$log" 2>&1 || rc=$?
  echo "$rc" >"$out/logs/$t.rc"
}

declare -A status_of
running=0
for t in "${targets[@]}"; do
  if [[ ! -x "$out/fuzz/fuzz_$t" ]]; then
    echo "fuzz.sh: $t: no fuzz_$t in $out/fuzz (session needs Qt 6 Core); skipped"
    status_of[$t]=skipped
    continue
  fi
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  echo "fuzz.sh: running $t for ${seconds}s"
  rm -f "$out/logs/$t.rc"
  run_target "$t" &
  running=$((running + 1))
done
wait

failed=0
printf '\n%-13s %8s %10s %8s %8s  %s\n' target seconds execs corpus crashes result
for t in "${targets[@]}"; do
  [[ "${status_of[$t]:-}" == skipped ]] && continue
  rc=$(cat "$out/logs/$t.rc" 2>/dev/null || echo "?")
  log="$out/logs/$t.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1 || true)
  # No "Done" line when the run stopped at a finding.
  time_s=$(grep -ao 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 | awk '{print $5}' || true)
  corpus=$(find "$out/work/$t" -type f | wc -l || true)
  # slow-unit-* files are reports of slow inputs, not findings.
  crashes=$(find "$out/crashes/$t" -type f -newer "$out/logs/$t.start" ! -name "slow-unit-*" | wc -l)
  result=ok
  if [[ "$rc" != 0 ]] || ((crashes > 0)); then
    result="FOUND (exit $rc): see $log and $out/crashes/$t/"
    failed=1
  fi
  printf '%-13s %8s %10s %8s %8s  %s\n' "$t" "${time_s:-?}" "${execs:-?}" "$corpus" "$crashes" \
    "$result"
done
if ((failed)); then
  echo "fuzz.sh: findings; reproduce one with: $out/fuzz/fuzz_TARGET CRASH_FILE" >&2
fi
exit "$failed"
