#!/usr/bin/env bash
# run.sh -- one command for each job on a fresh Debian machine.
#
#   ./run.sh demo    install what is missing, build (Release), run the default demo -> runs/demo/
#   ./run.sh test    install what is missing, build (Release), run the whole test suite (CTest)
#   ./run.sh asan    the same tests in a Debug build with -fsanitize=address,undefined
#   ./run.sh serial  the same tests in a Release build without OpenMP (AGINGSHEAR_OPENMP=OFF)
#   ./run.sh build   install what is missing and build only
#   ./run.sh deps    install the Debian packages only (idempotent; quiet when all is there)
#
# Builds go to build/ (Release), build-asan/ (sanitizers) and build-serial/ (no OpenMP). The
# executable is build/agingshear.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake make g++ git pkg-config
  libeigen3-dev libgsl-dev libsundials-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  googletest libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  ffmpeg
)
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}

deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "run.sh: installing missing Debian packages: ${missing[*]}" >&2
  local SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "run.sh: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    SUDO=sudo
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {  # build DIR [cmake args...]
  local dir=$1; shift
  mkdir -p "$dir"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >"$dir/configure.log" 2>&1 \
    || { cat "$dir/configure.log" >&2; exit 1; }
  if ! cmake --build "$dir" -j "$JOBS" >"$dir/build.log" 2>&1; then
    grep -E -A5 "error" "$dir/build.log" | head -60 >&2
    echo "run.sh: build failed, full log in $dir/build.log" >&2
    exit 1
  fi
  grep -E "warning:" "$dir/build.log" >&2 || true
}

tests() {  # tests DIR
  ctest --test-dir "$1" --output-on-failure -j "$JOBS" --timeout 600
}

job=${1:-demo}
case "$job" in
  deps) deps ;;
  build) deps; build build ;;
  demo) deps; build build; shift || true; build/agingshear demo --out runs/demo "$@" ;;
  test) deps; build build; tests build ;;
  asan) deps; build build-asan -DCMAKE_BUILD_TYPE=Debug -DAGINGSHEAR_SANITIZE=ON; \
        ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 tests build-asan ;;
  serial) deps; build build-serial -DAGINGSHEAR_OPENMP=OFF; tests build-serial ;;
  *) echo "usage: ./run.sh demo|test|asan|serial|build|deps" >&2; exit 2 ;;
esac
