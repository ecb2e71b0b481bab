#!/usr/bin/env bash
# Installs what GrainFrac needs on Debian 12, from Debian's packages only:
# deal.II 9.4 (with Trilinos, p4est, PETSc, HDF5, Boost, muparser, OpenMPI),
# the compiler and CMake, ccache for fast rebuilds, and Python 3 for the tests
# (with h5py, which reads the HDF5 output in a test).
# Idempotent: installs only what is missing. Run as root (or with sudo).
set -euo pipefail

packages=(libdeal.ii-dev cmake g++ make ccache python3 openmpi-bin python3-h5py)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all packages present (${packages[*]})."
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "install_dependencies: error: apt-get not found; GrainFrac's set-up script" \
       "supports Debian 12. Install deal.II 9.4 with Trilinos and p4est by hand." >&2
  exit 1
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install_dependencies: error: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install_dependencies: installing ${missing[*]} (takes about 2 minutes)..."
export DEBIAN_FRONTEND=noninteractive
if ! "${sudo_cmd[@]}" apt-get update -qq; then
  echo "install_dependencies: error: 'apt-get update' failed; check the network" \
       "connection to the Debian mirrors." >&2
  exit 1
fi
if ! "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/grainfrac_apt.log 2>&1; then
  echo "install_dependencies: error: 'apt-get install ${missing[*]}' failed;" \
       "the last lines of its log (/tmp/grainfrac_apt.log):" >&2
  tail -n 20 /tmp/grainfrac_apt.log >&2
  exit 1
fi
echo "install_dependencies: done."
