#!/usr/bin/env bash
# Builds and runs arcik's libFuzzer harnesses (docs/hardening.md), clang + ASan + UBSan.
#   scripts/fuzz.sh scene 600       # fuzz the scene loader for 600 s
#   scripts/fuzz.sh stl 600         # fuzz the STL reader for 600 s
#   scripts/fuzz.sh mesh 600        # fuzz capsule-mesh distances against brute force for 600 s
#   scripts/fuzz.sh all 30          # all three, one after the other (what CI runs)
#   scripts/fuzz.sh build           # only build them
# The working corpus grows in $FUZZ_DIR/corpus/<harness> (seeded from scenes/, the broken-scene
# tests, fuzz/seeds and fuzz/regressions); crashes, leaks, timeouts and out-of-memory inputs are
# written to $FUZZ_DIR/artifacts/<harness>/ and make the script exit non-zero.
# Environment: FUZZ_DIR (default build-fuzz), CLANGXX (default clang++-14), JOBS (default 2),
# FUZZ_ARGS (extra libFuzzer flags, e.g. -jobs=2).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
what=${1:-}
seconds=${2:-60}
dir=${FUZZ_DIR:-build-fuzz}
case "$dir" in /*) ;; *) dir="$here/$dir" ;; esac
clangxx=${CLANGXX:-clang++-14}
jobs=${JOBS:-2}

usage() { echo "usage: scripts/fuzz.sh scene|stl|mesh|all|build [seconds]" >&2; exit 2; }
[ -n "$what" ] || usage

command -v "$clangxx" >/dev/null || { echo "fuzz: error: $clangxx not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 1; }

build() {
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER="$clangxx" \
        -DARCIK_BUILD_FUZZERS=ON -DARCIK_SANITIZE=address,undefined \
        -DARCIK_BUILD_TESTS=OFF -DARCIK_BUILD_APPS=OFF >/dev/null
  cmake --build "$dir" -j "$jobs" --target fuzz_scene fuzz_stl fuzz_mesh
}

# run <harness> <seconds> <seed dirs...>
run() {
  local name=$1 secs=$2; shift 2
  local seeds=() d
  for d in "$@"; do [ -d "$d" ] && seeds+=("$d"); done
  local corpus="$dir/corpus/$name" artifacts="$dir/artifacts/$name/"
  local dict=()
  [ -f "$here/fuzz/$name.dict" ] && dict=(-dict="$here/fuzz/$name.dict")
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz: $name for ${secs} s (corpus $corpus)" >&2
  # Scenes name mesh files relative to their directory; run inside scenes/ so the seeds' meshes
  # exist. -timeout: one input taking 10 s is a hang; -rss_limit_mb: a blow-up is a finding.
  # shellcheck disable=SC2086
  (cd "$here/scenes" && "$dir/fuzz/fuzz_$name" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
     -max_len=4096 "${dict[@]}" -artifact_prefix="$artifacts" -print_final_stats=1 \
     ${FUZZ_ARGS:-} "$corpus" "${seeds[@]}")
}

# Any report aborts with libFuzzer's own exit code; ASan/UBSan stop at the first report.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

case "$what" in
  build) build ;;
  scene)
    build
    run scene "$seconds" "$here/scenes" "$here/tests/scenes/broken" "$here/fuzz/regressions/scene" ;;
  stl)
    build
    run stl "$seconds" "$here/scenes/meshes" "$here/fuzz/seeds/stl" "$here/fuzz/regressions/stl" ;;
  mesh)
    build
    run mesh "$seconds" "$here/fuzz/seeds/mesh" "$here/fuzz/regressions/mesh" ;;
  all)
    build
    run scene "$seconds" "$here/scenes" "$here/tests/scenes/broken" "$here/fuzz/regressions/scene"
    run stl "$seconds" "$here/scenes/meshes" "$here/fuzz/seeds/stl" "$here/fuzz/regressions/stl"
    run mesh "$seconds" "$here/fuzz/seeds/mesh" "$here/fuzz/regressions/mesh" ;;
  *) usage ;;
esac
