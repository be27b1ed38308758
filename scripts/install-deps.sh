#!/usr/bin/env bash
# Install the Debian 12 packages flowlayer needs, only those that are missing.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-dev zlib1g-dev libboost-dev
  libcli11-dev libfmt-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest # the Python module (python/, doc/python.md)
  python3-yaml # tests/docs/check_citation.py (CITATION.cff)
  slurm-wlm munge # tests/tools/slurm_campaign.sh (starts its own daemons, uses no /etc config)
  liggghts lammps # tests/export: exported decks run by the engines (binaries liggghts, lmp)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
