#!/usr/bin/env bash
# From a CalculiX run to a simulated chain: the ten-link pendulum with solid links.
#   1. solid_link_deck writes a 20-node brick mesh of the link and its matrix run;
#   2. CalculiX (ccx) writes the free link's mass and stiffness matrices;
#   3. flexcond-reduce imports them, ties interface points to the root and tip faces (rigid) and
#      the mid-section (distributing, a sensor), reduces to 8 ECB modes and writes the body file
#      and its visual part;
#   4. solid_link_pendulum runs the chain next to the beam chain and writes a VTK series.
# Output in results/solid_link/ (open chain.pvd in ParaView). Extra arguments go to step 4.
source "$(dirname "$0")/common.sh"
flexcond_install_deps calculix-ccx
cd "$FLEXCOND_ROOT"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF -DFLEXCOND_BUILD_BENCH=OFF -DFLEXCOND_NATIVE=ON \
  $(flexcond_cmake_args build/release) >/dev/null
cmake --build build/release -j "$FLEXCOND_JOBS" --target solid_link_deck flexcond-reduce solid_link_pendulum
out=results/solid_link
mkdir -p "$out"
./build/release/examples/solid_link_deck --out "$out"
(cd "$out" && ccx -i link > link.log 2>&1) || { echo "ccx failed: see $out/link.log" >&2; exit 1; }
./build/release/flexcond-reduce --calculix "$out/link" --point ROOT --point TIP --point MID:distributing --boundary TIP \
  --modes 8 --name solid_link --file "$out/solid_link.fcbody" --visual "$out/solid_link.fcvis"
./build/release/examples/solid_link_pendulum --body "$out/solid_link.fcbody" --visual "$out/solid_link.fcvis" \
  --vtk "$out" --csv "$out/tips.csv" "$@"
