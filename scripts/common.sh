# Shared by demo.sh, test.sh and bench.sh: make sure the Debian packages are there.
# As root, installs what is missing; otherwise prints the exact command and stops.
MOTIF_PACKAGES="cmake g++ make clang-format git libeigen3-dev libgtest-dev libbenchmark-dev liborocos-kdl-dev libfcl-dev liburdfdom-dev libmujoco-dev liblbfgs-dev liblinear-dev libcgal-dev libboost-graph-dev libgsl-dev python3-matplotlib python3-numpy chromium"

motif_install_packages() {
  local missing=()
  for p in $MOTIF_PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "motif needs these Debian packages; run as root:"
    echo "  apt-get install -y ${missing[*]}"
    exit 1
  fi
  echo "Installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
}

# Debian's python3 has python3-matplotlib; a pyenv or venv python3 on PATH may not.
motif_python() {
  if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then echo /usr/bin/python3; else echo python3; fi
}

# three.js for viewer/ from the npm registry, at the version viewer/package-lock.json pins.
# Without npm (or its registry) the viewer's browser test is skipped, and CMake says so.
motif_vendor_three() {
  bash "$(dirname "${BASH_SOURCE[0]}")/vendor_three.sh" || echo "motif: three.js not installed; the viewer's browser test will be skipped"
}
