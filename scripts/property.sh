#!/usr/bin/env bash
# The long run of the solver property runner (docs/fuzzing.md, "Solver properties"): builds
# prehensile-property in build/ if needed, runs random problems for the given time with
# nice -n 19, and shrinks every failure into tests/data/property-corpus/ (which CI replays).
#
#   scripts/property.sh --hours H | --seconds S [--seed N] [--starts N] [--jobs J] [--no-build]
#                       [-- extra prehensile-property arguments]
set -euo pipefail

usage() {
  cat <<'USAGE'
usage: scripts/property.sh --hours H | --seconds S [options] [-- runner arguments]
  --hours H     run for H hours (decimals allowed)
  --seconds S   run for S seconds
  --seed N      generator seed (default: the current time, printed)
  --first I     first problem index (default 0)
  --starts N    solver starts per problem (default 2)
  --jobs J      problems at the same time, one core each (default 1)
  --no-build    use build/ as it is
  --no-corpus   keep shrunk failures in the work folder only
Output: build/property-long/<seed>/ (log.txt, failures/); reproducers in
tests/data/property-corpus/<problem>-<property>/.
USAGE
}

seconds=""
seed="$(date +%s)"
first=0
starts=2
jobs=1
build=1
corpus=1
extra=()
while (($#)); do
  case "$1" in
    --hours) seconds="$(awk -v h="${2:?--hours needs a value}" 'BEGIN { printf "%d", h * 3600 }')"; shift 2 ;;
    --seconds) seconds="${2:?--seconds needs a value}"; shift 2 ;;
    --seed) seed="${2:?--seed needs a value}"; shift 2 ;;
    --first) first="${2:?--first needs a value}"; shift 2 ;;
    --starts) starts="${2:?--starts needs a value}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a value}"; shift 2 ;;
    --no-build) build=0; shift ;;
    --no-corpus) corpus=0; shift ;;
    --) shift; extra=("$@"); break ;;
    -h | --help) usage; exit 0 ;;
    *) echo "property.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if ! [[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]]; then
  echo "property.sh: give --hours H or --seconds S (a positive duration)" >&2
  exit 2
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${PREHENSILE_BUILD_DIR:-$root/build}"
runner="$build_dir/tests/property/prehensile-property"
if ((build)); then
  if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
    bash "$root/scripts/build.sh"
  else
    cmake --build "$build_dir" -j"${PREHENSILE_BUILD_JOBS:-2}" --target prehensile-property
  fi
fi
if [[ ! -x "$runner" ]]; then
  echo "property.sh: $runner is missing (build first, or drop --no-build)" >&2
  exit 2
fi

out="$build_dir/property-long/$seed"
mkdir -p "$out"
args=(--seed "$seed" --first "$first" --seconds "$seconds" --starts "$starts" --jobs "$jobs"
  --out "$out" --quiet)
if ((corpus)); then args+=(--shrink-to "$root/tests/data/property-corpus"); fi
echo "property.sh: seed $seed, $seconds s, $starts starts, $jobs job(s); log $out/log.txt"
status=0
nice -n 19 "$runner" "${args[@]}" "${extra[@]}" 2>&1 | tee "$out/log.txt" || status=$?
exit "$status"
