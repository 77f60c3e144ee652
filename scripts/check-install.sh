#!/usr/bin/env bash
# Uses an installed Prehensile as a user would: installs the build to a temporary prefix,
# builds the plugin template out of tree against it with find_package(Prehensile), moves the
# prefix (nothing may point at where it was installed), then the installed CLI lists and
# solves with that plugin and solves example 2, and the installed Python module imports.
# --hide-checkout also renames the checkout for those steps (CI), so that nothing can fall
# back to it; it is renamed back on exit.
# Usage: scripts/check-install.sh [--hide-checkout]   (build folder: $PREHENSILE_BUILD_DIR or
# ./build; extra CMake arguments for the plugin's build: $PREHENSILE_PLUGIN_CMAKE_ARGS)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${PREHENSILE_BUILD_DIR:-$root/build}"
hide=0
if [[ "${1:-}" == "--hide-checkout" ]]; then hide=1; fi

work="$(mktemp -d)"
hidden=""
cleanup() {
  if [[ -n "$hidden" && -d "$hidden" && ! -e "$root" ]]; then mv "$hidden" "$root"; fi
  rm -rf "$work"
}
trap cleanup EXIT
say() { echo "check-install: $*"; }
fail() { echo "check-install: FAILED: $*" >&2; exit 1; }

python="$(sed -n 's/^_\{0,1\}Python_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt" 2> /dev/null | head -n 1)"
python="${python:-/usr/bin/python3}"

say "installing $build to a temporary prefix"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/prehensile-cli lib/libprehensile_core.so lib/libprehensile_render.so \
  lib/cmake/Prehensile/PrehensileConfig.cmake include/prehensile/core/plugin/hand_plugin.hpp \
  share/prehensile/resources/problems/example2.json share/prehensile/hands/schunk_sah \
  lib/prehensile/plugins/libprehensile_hand_schunk_sah.so; do
  [[ -e "$work/prefix/$f" ]] || fail "the install lacks $f"
done

say "building the plugin template out of tree with find_package(Prehensile)"
cp -r "$root/plugins/template" "$work/my_hand"
generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
# shellcheck disable=SC2086
cmake -S "$work/my_hand" -B "$work/my_hand/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" ${PREHENSILE_PLUGIN_CMAKE_ARGS:-} > "$work/plugin.log"
cmake --build "$work/my_hand/build" >> "$work/plugin.log" || { cat "$work/plugin.log"; exit 1; }
plugin="$work/my_hand/build/libmy_hand_plugin.so"
[[ -f "$plugin" ]] || fail "the template built no $plugin"
[[ -f "$work/my_hand/build/libmy_hand_plugin.plugin.json" ]] ||
  fail "the template's build wrote no metadata file"
# One core in the process: the plugin needs the installed shared core, not a copy of its own.
readelf -d "$plugin" | grep -q 'NEEDED.*libprehensile_core\.so' ||
  fail "the plugin does not link the shared core"

# Installed as a user would find it: the prefix moved elsewhere after the install.
mv "$work/prefix" "$work/moved"
prefix="$work/moved"
if ((hide)); then
  hidden="$root.hidden-by-check-install"
  mv "$root" "$hidden"
  say "checkout moved out of the way"
fi
cd "$work"
cli="$prefix/bin/prehensile-cli"

say "listing hands with the out-of-tree plugin"
"$cli" hands --plugin-path "$work/my_hand/build" > "$work/hands.txt" 2> "$work/hands.err" ||
  { cat "$work/hands.txt" "$work/hands.err"; fail "prehensile-cli hands"; }
grep -Eq '^my_hand +plugin +2 +4 ' "$work/hands.txt" || { cat "$work/hands.txt"; fail "my_hand not listed"; }
grep -Eq "^schunk_sah +plugin .*$prefix/lib/prehensile/plugins/" "$work/hands.txt" ||
  { cat "$work/hands.txt"; fail "the installed plugins are not the ones listed"; }
if grep -q "$root" "$work/hands.txt" "$work/hands.err"; then
  cat "$work/hands.txt" "$work/hands.err"; fail "hands found in the checkout"
fi

"$cli" hands --no-load --plugin-path "$work/my_hand/build" > "$work/hands-no-load.txt" ||
  fail "prehensile-cli hands --no-load"
grep -Eq '^my_hand +plugin +0\.1\.0 ' "$work/hands-no-load.txt" ||
  { cat "$work/hands-no-load.txt"; fail "my_hand not listed from its metadata"; }
grep -Eq '^schunk_sah +plugin ' "$work/hands-no-load.txt" ||
  { cat "$work/hands-no-load.txt"; fail "the installed plugins' metadata is missing"; }

say "solving with the out-of-tree plugin"
cat > "$work/my_hand_problem.json" << 'JSON'
{
  "format": "prehensile-problem/1",
  "name": "my_hand_ellipse",
  "hand": "my_hand",
  "object": {"type": "ellipse", "semi_axes": [0.7, 0.6]},
  "contact_defaults": {"model": "PCWF", "friction": 0.5, "stiffness": [1, 1]},
  "contacts": [{"finger": "f1"}, {"finger": "f2"}],
  "solver": {"starts": 4, "seed": 1}
}
JSON
"$cli" solve "$work/my_hand_problem.json" --plugin-path "$work/my_hand/build" --quiet \
  --out "$work/my_hand_solution.json" > "$work/solve1.txt" || { cat "$work/solve1.txt"; fail "solve with my_hand"; }
grep -q '"name": "my_hand"' "$work/my_hand_solution.json" || fail "the solution is not my_hand's"

say "solving example 2 from the installed data"
"$cli" solve --example 2 --starts 2 --threads 2 --quiet --out "$work/example2.json" \
  > "$work/solve2.txt" || { cat "$work/solve2.txt"; fail "solve --example 2"; }
grep -Eq '^starts +2' "$work/solve2.txt" || { cat "$work/solve2.txt"; fail "example 2 ran no starts"; }
"$cli" render "$work/example2.json" --out "$work/example2.png" --size 160x120 ||
  fail "render of example 2"

python_dir="$prefix/lib/python3/dist-packages"
if compgen -G "$python_dir/prehensile*.so" > /dev/null; then
  say "importing the installed Python module"
  # The interpreter the module was built for (the build's cache was read before the move).
  PYTHONPATH="$python_dir" "$python" -c "
import prehensile
p = prehensile.load_problem('$prefix/share/prehensile/resources/problems/example1.json')
r = prehensile.solve(p, starts=2, threads=2, seed=1)
assert r.stats['starts'] == 2, r.stats
assert all(str(d).startswith('$prefix') for d in prehensile.data_dirs()), prehensile.data_dirs()
print('check-install: python', prehensile.__version__, len(r.solutions), 'solutions')
"
fi
say "ok"
