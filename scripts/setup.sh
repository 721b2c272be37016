#!/usr/bin/env bash
# Installs every build, test and plotting dependency of simtune from Debian packages, and builds
# Simbody in Release from Debian's own source package (below). Idempotent: packages already
# present and a Simbody build already installed are skipped. Works as root or through sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang clang-format libclang-rt-14-dev
  libsimbody-dev libeigen3-dev libboost-dev libboost-filesystem-dev libboost-program-options-dev
  libsundials-dev libfcl-dev libccd-dev libyaml-cpp-dev liburdfdom-dev liburdfdom-headers-dev
  libnlopt-cxx-dev libnlopt-dev libsqlite3-dev sqlite3 libspdlog-dev libfmt-dev libcli11-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev liblapack-dev libblas-dev patchelf
  python3 python3-matplotlib python3-numpy python3-pil python3-websocket python3-jsonschema
  python3-yaml python3-pytest python3-pandas python3-scipy pybind11-dev python3-pybind11 python3-dev
  libmujoco-dev
  chromium libjs-three
  libopenmpi-dev openmpi-bin libboost-mpi-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    if [ ${#missing[@]} -gt 0 ]; then
      echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1
    fi
  fi
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# --- Simbody in Release, built from Debian's own source package -------------------------------
# Debian's libsimbody is compiled without -DNDEBUG (asserts and checked casts on every cache
# access), which makes every realize() about 2x slower. The same source, built in Release, is
# installed once to a fixed prefix outside the clone, so later clones and CI reuse it. The build
# (~15 min on 2 cores) is skipped when the prefix already holds it. SIMTUNE_SIMBODY=debian skips it
# altogether (the build then falls back to the binary package; docs/performance.md).
SIMBODY_PREFIX="${SIMTUNE_SIMBODY_PREFIX:-/opt/simtune/simbody-3.7-release}"
SIMBODY_STAMP="$SIMBODY_PREFIX/share/simtune/simbody-build.txt"
build_simbody_release() {
  if [ "${SIMTUNE_SIMBODY:-release}" = "debian" ]; then
    echo "setup: SIMTUNE_SIMBODY=debian: using Debian's libsimbody-dev as it is"
    return 0
  fi
  if [ -f "$SIMBODY_STAMP" ]; then
    # Its libraries must find each other in the prefix, not Debian's copies in /usr/lib (a mix of
    # the two builds has mismatched layouts): an install without that RUNPATH gets it set.
    local lib
    for lib in "$SIMBODY_PREFIX"/lib/libSimTK*.so.*; do
      if ! readelf -d "$lib" | grep -q "RUNPATH.*$SIMBODY_PREFIX/lib"; then
        $SUDO patchelf --set-rpath "$SIMBODY_PREFIX/lib" "$lib"
      fi
    done
    echo "setup: Simbody Release build found in $SIMBODY_PREFIX"
    return 0
  fi
  # apt-get source needs deb-src entries: mirror the configured Debian archive's deb entries.
  local src_list=/etc/apt/sources.list.d/simtune-deb-src.sources
  if ! grep -rqs '^Types:.*deb-src\|^deb-src ' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
        $SUDO tee "$src_list" >/dev/null
    elif [ -f /etc/apt/sources.list ]; then
      grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' |
        $SUDO tee /etc/apt/sources.list.d/simtune-deb-src.list >/dev/null
    fi
    $SUDO apt-get update -qq
  fi
  local work
  work="$(mktemp -d)"
  trap 'echo "setup: the Simbody build failed; its logs are in '"$work"'" >&2' ERR
  echo "setup: building Simbody 3.7 in Release from Debian's source package (in $work)"
  (cd "$work" && apt-get source -qq simbody >/dev/null)
  local src
  src="$(find "$work" -maxdepth 1 -type d -name 'simbody-*' | head -n1)"
  cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$SIMBODY_PREFIX" -DCMAKE_INSTALL_RPATH="$SIMBODY_PREFIX/lib" \
    -DBUILD_VISUALIZER=OFF -DBUILD_EXAMPLES=OFF \
    -DBUILD_TESTING=OFF -DINSTALL_DOCS=OFF -DBUILD_TESTS_AND_EXAMPLES_STATIC=OFF \
    -DBUILD_TESTS_AND_EXAMPLES_SHARED=OFF \
    -DSIMBODY_VISUALIZER_INSTALL_DIR="$SIMBODY_PREFIX/libexec/simbody" >"$work/configure.log"
  cmake --build "$work/build" -j "$(nproc)" >"$work/build.log"
  $SUDO cmake --install "$work/build" >"$work/install.log"
  $SUDO mkdir -p "$(dirname "$SIMBODY_STAMP")"
  printf 'source=%s\nbuild_type=Release\nndebug=1\n' "$(basename "$src")" |
    $SUDO tee "$SIMBODY_STAMP" >/dev/null
  rm -rf "$work"
  echo "setup: Simbody Release installed in $SIMBODY_PREFIX"
}
build_simbody_release
