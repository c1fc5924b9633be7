#!/usr/bin/env bash
# Builds the OMPL + FCL peer (shared/tools/ompl_fcl_bench) with Debian's packages only,
# to /tmp/ompl_fcl/ompl_fcl_bench, where benchmarks/peer.py looks for it ($IRRT_PEER_BENCH
# overrides that there; IRRT_PEER_BUILD here). The lines are the peer README's.
#   scripts/build_peer.sh [PATH/TO/shared/tools/ompl_fcl_bench]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="${1:-$here/../../shared/tools/ompl_fcl_bench}"
build="${IRRT_PEER_BUILD:-/tmp/ompl_fcl}"
test -f "$src/CMakeLists.txt" || { echo "peer sources not found at $src" >&2; exit 1; }
src="$(cd "$src" && pwd)"
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
$sudo apt-get update
$sudo apt-get install -y libompl-dev libfcl-dev libassimp-dev libccd-dev libeigen3-dev \
    libboost-serialization-dev libboost-filesystem-dev libboost-system-dev \
    libboost-program-options-dev cmake g++
mkdir -p "$build"
cd "$build"
cmake "$src" -DCMAKE_BUILD_TYPE=Release
make
echo "built $build/ompl_fcl_bench"
