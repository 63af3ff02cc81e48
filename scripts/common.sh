# Shared by run.sh and test.sh: install missing Debian packages when root, pick ccache and a
# parallel level that fits a 2-core machine.
set -euo pipefail
FLEXCOND_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FLEXCOND_PACKAGES=(cmake g++ make libeigen3-dev libboost-dev doctest-dev libbenchmark-dev libspectra-dev ccache ninja-build gnuplot-nox)

# flexcond_install_deps [extra packages...]: the common list and the caller's extras.
flexcond_install_deps() {
  local missing=()
  for p in "${FLEXCOND_PACKAGES[@]}" "$@"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ]; then
      echo "flexcond: installing ${missing[*]}"
      apt-get update -qq || true
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
    else
      echo "flexcond: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
      exit 1
    fi
  fi
}

# flexcond_cmake_args <build dir>: Ninja for a new build directory (it schedules the Eigen-heavy
# units better than make); an existing directory keeps the generator it was made with.
flexcond_cmake_args() {
  local args=(-DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
  if [ -n "${1:-}" ] && [ ! -f "$1/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
    args+=(-G Ninja)
  fi
  # FLEXCOND_TU_LOG=<file>: every compile also timed into <file> (scripts/tu_time.sh), e.g. for the
  # per-unit table of a cold .ci/run (docs/development.md).
  local launcher=()
  [ -n "${FLEXCOND_TU_LOG:-}" ] && launcher+=("$FLEXCOND_ROOT/scripts/tu_time.sh")
  command -v ccache >/dev/null 2>&1 && launcher+=(ccache)
  if [ ${#launcher[@]} -gt 0 ]; then
    local IFS=';'
    args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=${launcher[*]}")
  fi
  echo "${args[@]}"
}

# Exported here, not inside flexcond_cmake_args: that runs in a command substitution's subshell.
export CCACHE_DIR="${CCACHE_DIR:-$FLEXCOND_ROOT/.ccache}"
FLEXCOND_JOBS="${FLEXCOND_JOBS:-$(nproc 2>/dev/null || echo 2)}"
