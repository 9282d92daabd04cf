#!/usr/bin/env bash
# The test suite under ThreadSanitizer against a oneTBB that is itself built with
# -fsanitize=thread (Debian's libtbb is not, and TSan cannot see the synchronisation inside an
# uninstrumented library). Builds oneTBB from Debian's own source package (the same 2021.8.0
# the normal build links), then shatter with -DSHATTER_SANITIZE=thread against it, then runs
# every test with no suppressions. About 15 min of building and 45 core-minutes of tests on
# the 2-core machine. Run as root on Debian 12 (adds a deb-src entry for apt-get source).
# Usage: tools/sanitizers/tsan-suite.sh [WORK_DIR] (default /tmp/shatter-tsan)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
work="${1:-/tmp/shatter-tsan}"
mkdir -p "$work"
"$repo"/tools/install-deps.sh
if [ ! -f /etc/apt/sources.list.d/debian-src.sources ]; then
  cat > /etc/apt/sources.list.d/debian-src.sources <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  apt-get update -qq
fi
command -v dpkg-source > /dev/null || apt-get install -y --no-install-recommends dpkg-dev
cd "$work"
if [ ! -d onetbb-src ]; then
  apt-get source --download-only onetbb
  dpkg-source -x onetbb_*.dsc onetbb-src > /dev/null
fi
flags="-fsanitize=thread -fno-omit-frame-pointer"
if [ ! -f prefix/lib/libtbb.so ]; then
  cmake -S onetbb-src -B tbb-build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
    -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread -DCMAKE_INSTALL_PREFIX="$work/prefix" > tbb-cmake.log
  cmake --build tbb-build -j2 > tbb-build.log
  cmake --install tbb-build > /dev/null
fi
cmake -S "$repo" -B shatter-build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHATTER_SANITIZE=thread -DSHATTER_BUILD_BENCH=OFF \
  -DTBB_DIR="$work/prefix/lib/cmake/TBB" > shatter-cmake.log
cmake --build shatter-build -j2 --target shatter_tests
# The binary must load the instrumented libtbb (RPATH into the prefix).
ldd shatter-build/shatter_tests | grep -q "$work/prefix/lib/libtbb.so" || { echo "not linked to the TSan oneTBB" >&2; exit 1; }
# No suppressions: a race report fails its test (TSan's exit code 66).
TSAN_OPTIONS="halt_on_error=0 report_signal_unsafe=0" ctest --test-dir shatter-build -j2 --timeout 3000 --output-on-failure
