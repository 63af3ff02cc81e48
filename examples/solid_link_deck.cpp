// Writes the CalculiX decks of a solid link (set-up wing): DIR/link_mesh.inp, a structured mesh of
// 20-node bricks with node sets ROOT, TIP and MID, and DIR/link.inp, the matrix run on it. Run
// `ccx -i link` in DIR, then flexcond-reduce --calculix DIR/link (scripts/solid_link.sh).
//
//   solid_link_deck --out DIR [--length 1] [--section 0.02x0.02] [--elements 20x2x2]
//                   [--E 2e11] [--nu 0.3] [--rho 7800]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "flexcond/import/calculix_deck.hpp"

int main(int argc, char** argv) {
  flexcond::import::BrickLink link;  // the default link's size and steel
  std::string out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* v = argv[i + 1];
    if (key == "--out") out = v;
    else if (key == "--length") link.length = std::atof(v);
    else if (key == "--section" && std::sscanf(v, "%lfx%lf", &link.width, &link.height) == 2) {
    } else if (key == "--elements" && std::sscanf(v, "%dx%dx%d", &link.nx, &link.ny, &link.nz) == 3) {
    } else if (key == "--E") link.E = std::atof(v);
    else if (key == "--nu") link.nu = std::atof(v);
    else if (key == "--rho") link.rho = std::atof(v);
    else {
      std::fprintf(stderr, "solid_link_deck: bad option %s %s\n", argv[i], v);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "usage: solid_link_deck --out DIR [--length L] [--section BxH] [--elements NXxNYxNZ] ...\n");
    return 2;
  }
  try {
    const int nodes = flexcond::import::write_brick_link_mesh(out + "/link_mesh.inp", link);
    flexcond::import::write_matrix_run(out + "/link.inp", "link_mesh.inp");
    std::printf("solid_link_deck: %s/link_mesh.inp (%d nodes, %d x %d x %d C3D20), %s/link.inp\n", out.c_str(), nodes,
                link.nx, link.ny, link.nz, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "solid_link_deck: %s\n", e.what());
    return 2;
  }
  return 0;
}
