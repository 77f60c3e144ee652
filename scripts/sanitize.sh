#!/usr/bin/env bash
# Builds the test suite with a sanitizer and runs it.
#
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer over the whole
#                                 suite (core, render, plugins, GUI), in build-asan/
#   scripts/sanitize.sh thread    ThreadSanitizer over the multi-start solver, batch synthesis
#                                 and the GUI's background solve, in build-tsan/
#
# Any report fails the run: UBSan does not recover, ASan and TSan stop at their first error.
# Reports from system libraries we link but do not build (Mesa, Qt's X11 plumbing,
# fontconfig) are suppressed by tests/sanitizers/*.supp, each entry with its reason.
# Extra arguments go to ctest, e.g. -R core_tests.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
kind="${1:-address}"
shift || true
bash "$root/scripts/install-deps.sh"
supp="$root/tests/sanitizers"
# -O1 keeps Eigen-heavy code within a few times its Release speed; -g1 gives stack lines.
flags=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
  -DPREHENSILE_WERROR=ON -DPREHENSILE_BUILD_BENCH=OFF)
case "$kind" in
  address)
    build="${PREHENSILE_BUILD_DIR:-$root/build-asan}"
    cmake -S "$root" -B "$build" "${flags[@]}" -DPREHENSILE_SANITIZE=address
    cmake --build "$build" -j"$(nproc)"
    export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1"
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
    # Left to the release stage: tests that repeat, at length, code paths other tests take
    # here (the geometry check over every shipped problem, the mesh-versus-ellipsoid energies,
    # the thin-phalanx optimum, the 100k-triangle query cost, the second batch-sharding run,
    # the 16-dof hand's feasible fraction,
    # the full diagnosis of the printed Example 1, the shipped-mesh solves but the box's, the
    # second and third pad solves, the CLI and import solves of the package-mesh hand, the
    # clearance-versus-exact-check sweeps, which the gradient tests on the same objects cover
    # here, the large-object geometry checks but the large box's, the shipped hands' default
    # problems and the two-synergy solve, whose paths the example solves and the synergy
    # gradient test take here), and the solver property runs (label "property", the corpus replay included): here
    # a few random problems, each in its own process.
    slow='^Shipped/ShippedProblemsGeometry|^MeshGrasp.EllipsoidMeshMatchesParametricEnergies$'
    slow+='|^GraspSynthesis.Example1WithLineThinPhalanges'
    slow+='|^BatchCommand.TwoShardsCoverTheBatchExactlyOnce$|^SixteenDofHand\.'
    slow+='|^GraspSynthesis.PaperExample1IsDiagnosedAsBlockedByTheMinimumTorque$'
    slow+='|^Objects/ShippedObject.SahFindsFeasibleGraspOnTheMesh/"(tool_handle|mug|blob)"$'
    slow+='|^FingertipPad\.(ZeroExtentPadEqualsTheFixedPoint|SahWithPadsGraspsSpheres)$'
    slow+='|^FingertipPad\.FixedPointsCannotGraspTheSphere$'
    slow+='|^HandImport\.PackageMeshHandInMetresSolvesUnedited$|^Cli\.PackagePathResolvesTheHandsMeshes$'
    slow+='|^PenetrationConstraints\.RowsNeverClaimMoreClearanceThanTheExactCheck'
    slow+='|^MeshClearance\.AgreesWithParametricEllipsoid$'
    slow+='|^GeometryChecker\.MeshDepthAgreesWithTheExactOneOnAnEllipsoid$'
    slow+='|^GraspEquivalence\.ARunListsNoGraspTwice$'
    slow+='|^Sah/LargeObjectGeometry\.FeasibleGraspsDoNotPenetrate/sah_(bottle|cylinder|m_meshes_)'
    slow+='|^BatchCommand.KilledAndResumedGivesTheSameFilesAsOneRun$'
    slow+='|^KinestaticProblem.FourFingerPadGradientsMatchFiniteDifferences$'
    slow+='|^DefaultProblem.EveryShippedHandStartsFromAProblemThatSolves$'
    slow+='|^Synergies.Example2OnTwoSynergiesFindsVerifiedGrasps$'
    slow+='|^property_'
    ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 1500 \
      -E "^gui_tests\$|$slow" "$@"
    "$build/tests/property/prehensile-property" --seed 1 --count "${PREHENSILE_ASAN_PROPERTY_COUNT:-6}" \
      --starts 1 --determinism-every 3 --no-shrink --out "$build/property-out" --quiet
    # The workbench's suite ends with LeakSanitizer reports from libraries unloaded before exit
    # (the stacks name no module, so no suppression can match them): its memory errors and
    # undefined behaviour are checked, its leaks are not.
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
      ctest --test-dir "$build" --output-on-failure --timeout 1500 -R '^gui_tests$' "$@"
    ;;
  thread)
    build="${PREHENSILE_BUILD_DIR:-$root/build-tsan}"
    cmake -S "$root" -B "$build" "${flags[@]}" -DPREHENSILE_SANITIZE=thread
    targets=(core_tests prehensile-cli)
    if grep -q '^PREHENSILE_BUILD_GUI:BOOL=ON' "$build/CMakeCache.txt"; then
      targets+=(gui_tests prehensile)
    fi
    cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
    # die_after_fork=0: QProcess (the autosave test starts the real workbench) forks a
    # threaded process and execs at once.
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:die_after_fork=0:suppressions=$supp/tsan.supp"
    # The threaded parts: the solver's thread pool, cancellation and progress, batch
    # synthesis, and the workbench's background solve.
    # The threaded paths; the long single-threaded repeats (already run under ASan or in the
    # release stage) are left out.
    "$build/tests/core_tests" \
      --gtest_filter='GraspSynthesis.*:SolverRobustness.*:Batch*.*:*Cancel*:*Thread*-GraspSynthesis.Example1WithLineThinPhalanges*:GraspSynthesis.PaperExample1IsDiagnosedAsBlockedByTheMinimumTorque:BatchCommand.KilledAndResumedGivesTheSameFilesAsOneRun'
    if [[ " ${targets[*]} " == *" gui_tests "* ]]; then
      ctest --test-dir "$build" --output-on-failure -R '^gui_tests$' --timeout 1500 "$@"
    fi
    ;;
  *)
    echo "usage: scripts/sanitize.sh address|thread [ctest arguments]" >&2
    exit 2
    ;;
esac
