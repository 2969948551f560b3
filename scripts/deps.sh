#!/usr/bin/env bash
# Installs, with apt-get, the Debian packages chop needs that are missing.
#   scripts/deps.sh build   what building chop needs
#   scripts/deps.sh test    that, plus what the tests need (GoogleTest, Graphviz, Chromium, clang, mold, the
#                           openssl tool (the serve tests make their own certificate),
#                           pybind11, Python headers and pytest for the Python module, and
#                           Debian's ROS 1 for the chop_ros node and its rostest tests)
set -euo pipefail
build_pkgs=(g++ cmake ninja-build pkg-config libcli11-dev nlohmann-json3-dev libfmt-dev libcpp-httplib-dev libssl-dev)
test_pkgs=(libgtest-dev libgmock-dev libbenchmark-dev graphviz chromium python3 python3-yaml python3-jsonschema curl nodejs npm clang-14 mold
  openssl)
python_pkgs=(pybind11-dev python3-dev python3-pytest)
ros_pkgs=(ros-core-dev libactionlib-dev libactionlib-msgs-dev python3-rospy python3-actionlib
  python3-actionlib-msgs python3-rostest ros-message-generation catkin ros-std-msgs)
test_pkgs+=("${python_pkgs[@]}" "${ros_pkgs[@]}")
# libtomlplusplus-dev reads chop serve --config; help2man writes the man pages from --help;
# dpkg-dev (dpkg-shlibdeps) and file let CPack make the Debian packages. The tests check
# them with lintian, systemd's systemd-analyze (the unit) and man-db (the man pages).
build_pkgs+=(libtomlplusplus-dev help2man dpkg-dev file)
test_pkgs+=(lintian systemd man-db)
case "${1:-build}" in
  build) want=("${build_pkgs[@]}") ;;
  test) want=("${build_pkgs[@]}" "${test_pkgs[@]}") ;;
  *) echo "usage: scripts/deps.sh build|test" >&2; exit 2 ;;
esac
# A package counts as there when dpkg has it, or, for Node.js and npm, when their commands
# are there: a machine may have Node.js from another build that bundles npm, and Debian's
# npm package conflicts with it.
provided_by_command() {
  case "$1" in
    nodejs) command -v node >/dev/null ;;
    npm) command -v npm >/dev/null ;;
    *) return 1 ;;
  esac
}
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  provided_by_command "$p" && continue
  missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
