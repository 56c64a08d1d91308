# Sourced by scripts/test and scripts/demo: installs what is missing and builds into build/.
# Debian 12 packages only (ROS 1 "Noetic line" from Debian itself).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"   # Debian's python3 (with ROS modules) first

ASCENT_PACKAGES=(
  build-essential cmake catkin libroscpp-dev ros-message-generation ros-message-runtime
  libstd-msgs-dev libstd-srvs-dev libgeometry-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  ros-std-msgs ros-std-srvs ros-geometry-msgs ros-nav-msgs ros-visualization-msgs ros-actionlib-msgs
  libros-rosgraph-msgs-dev python3-rosgraph-msgs python3-rospy python3-roslaunch
  librostest-dev python3-rostest rosbash ros-core python3-rosservice python3-rostopic
  python3-std-msgs python3-std-srvs python3-geometry-msgs python3-nav-msgs python3-visualization-msgs
  libroslib-dev libactionlib-dev libtrajectory-msgs-dev libdiagnostic-updater-dev libtf2-ros-dev
  python3-actionlib python3-trajectory-msgs python3-diagnostic-msgs python3-tf2-ros
  libnlopt-cxx-dev coinor-libipopt-dev pkg-config libeigen3-dev googletest libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  python3-yaml python3-numpy python3-matplotlib clang-format clang libclang-rt-14-dev
)

ascent_install_missing() {
  local missing=()
  for p in "${ASCENT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "[setup] installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
  fi
}

# ascent_build DIR [extra cmake args...]
# The package is the repository root, and rosrun ignores executables under <package>/build/, so
# the devel space of build/ lives in .devel/ with build/devel a link to it: after a build,
# `source build/devel/setup.bash` makes rosrun and roslaunch find the package.
ascent_build() {
  local dir="$1"; shift
  local extra=()
  mkdir -p "$dir"
  if [ "$dir" = "$ROOT/build" ]; then
    extra=(-DCATKIN_DEVEL_PREFIX="$ROOT/.devel")
    if [ -d "$dir/devel" ] && [ ! -L "$dir/devel" ]; then rm -rf "$dir/devel"; fi
    ln -sfn ../.devel "$dir/devel"
  fi
  cmake -S "$ROOT" -B "$dir" -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release "${extra[@]}" "$@" \
    >"$dir/cmake.log" 2>&1 || { cat "$dir/cmake.log"; return 1; }
  cmake --build "$dir" -- -j"$(nproc)"
}
