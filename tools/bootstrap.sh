#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for radmesh and runs it: installs the missing Debian
# packages (as root, or through sudo), configures and builds Release, then
#   bootstrap.sh demo  -> refines the built-in Cornell box, writes out/cornell_box.{ply,obj,json}
#   bootstrap.sh test  -> runs the whole test suite (ctest)
set -euo pipefail

mode="${1:-demo}"
if [[ "$mode" != demo && "$mode" != test ]]; then
  echo "usage: tools/bootstrap.sh [demo|test]" >&2
  exit 2
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

packages=(
  build-essential cmake ninja-build pkg-config  # pkg-config: TBB's CMake package asks for hwloc through it
  libopenmesh-dev libembree-dev libeigen3-dev libopenexr-dev libimath-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev
  clang libclang-rt-14-dev  # the libFuzzer targets (test/fuzz)
  libtinygltf-dev
  libpng-dev
  libstb-dev  # stb_image: the mean colour of map_Kd textures (src/scene/texture_mean.cpp)
  libassimp-dev  # glTF/FBX/COLLADA/3DS/PLY scene input (src/scene/assimp_reader.cpp)
  assimp-testmodels  # real exporters' OBJ, glTF 2.0 and PLY files for the corpus test (test/catalogue/assimp_corpus_test.cpp)
  python3-matplotlib  # `radmesh compare` draws its charts with tools/charts.py
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}" >&2
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake --preset release >/dev/null

case "$mode" in
  demo)
    cmake --build --preset release --target radmesh
    mkdir -p out
    ./build/release/tools/radmesh/radmesh refine cornell-box \
      -o out/cornell_box.ply -o out/cornell_box.obj --report out/cornell_box.json
    ;;
  test)
    # The end-to-end tests (ctest label e2e: test/cli, test/compare and test/catalogue run the
    # executable on whole scenes) in Release, with the benchmarks built so that they cannot rot
    # (not run: timings are no test). The unit tests run once, under the sanitizers below (a
    # plain `cmake --build --preset release && ctest --preset release` runs them in Release too).
    cmake --build --preset release --target e2e_tests radmesh_bench
    ctest --preset release -L e2e -j2
    # Every unit test (test/<module>) under AddressSanitizer + UndefinedBehaviorSanitizer (-O1,
    # build/asan): any report aborts the test. The asan preset leaves the e2e tests and the
    # executable out (RADMESH_BUILD_E2E_TESTS, RADMESH_BUILD_TOOLS OFF): at 10-20x the Release
    # time they were most of the sanitizer run; the readers they feed bad input to are fuzzed
    # under the sanitizers below. Suppressions (only for other libraries' reports, each with its
    # reason) live in test/sanitizers/.
    cmake --preset asan >/dev/null
    cmake --build --preset asan
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1 \
      LSAN_OPTIONS="suppressions=$root/test/sanitizers/lsan.supp" \
      UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/test/sanitizers/ubsan.supp" \
      ctest --preset asan -j2
    # libFuzzer targets (clang, build/fuzz), each for a bounded time from its seed corpus.
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz --target fuzzers
    ./test/fuzz/run_fuzzers.sh build/fuzz 60
    ;;
  *)
    echo "usage: tools/bootstrap.sh [demo|test]" >&2
    exit 2
    ;;
esac
