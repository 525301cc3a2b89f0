#!/usr/bin/env bash
# Install the Debian 12 packages HVR needs to build and test against
# ParaView 5.11, then fetch the test data (scripts/fetch-data.sh).
# Idempotent: prints nothing and touches nothing when all are installed.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"

packages=(
  paraview paraview-dev python3-paraview
  libopenmpi-dev openmpi-bin libtbb-dev libgtest-dev
  qtbase5-dev qttools5-dev qttools5-dev-tools libqt5svg5-dev
  libqt5opengl5-dev libqt5x11extras5-dev qtxmlpatterns5-dev-tools
  libboost-dev libexpat1-dev libeigen3-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libfreetype-dev libgdal-dev libgl2ps-dev libglew-dev libhdf5-mpi-dev
  libjpeg-dev liblz4-dev liblzma-dev libxml2-dev libnetcdf-dev
  libgl-dev libglu1-mesa-dev libpng-dev python3-dev libtheora-dev
  libtiff-dev libx11-dev libxt-dev zlib1g-dev libdouble-conversion-dev
  libutfcpp-dev python3-mpi4py xvfb xauth cmake make g++
  python3-numpy python3-pil
  # make bench-accuracy and make study draw their plots with it
  python3-matplotlib
  # scripts/gui-screenshots.py dumps the Xvfb screen with xwd for the user guide's pictures
  x11-apps
  # make bench-peers generates its strongly graded mesh (a boundary layer around a cylinder,
  # cell volumes over more than 6 decades) with gmsh, driven from Python (scripts/graded-mesh.py)
  gmsh python3-gmsh
)

# One dpkg-query call for all packages; unknown names are simply absent
# from its output (its "no packages found" errors are discarded).
declare -A installed=()
while read -r name status; do
  [[ "$status" == installed ]] && installed["$name"]=1
done < <(dpkg-query -W -f='${Package} ${db:Status-Status}\n' "${packages[@]}" 2>/dev/null || true)

missing=()
for p in "${packages[@]}"; do
  [[ -n "${installed[$p]:-}" ]] || missing+=("$p")
done

if (( ${#missing[@]} > 0 )); then
  if (( EUID == 0 )); then
    sudo=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root, no sudo" >&2
    exit 1
  fi
  echo "install-deps: installing: ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

"$here/fetch-data.sh"
