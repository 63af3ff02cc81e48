// CalculiX input decks (declared in flexcond/import/calculix_deck.hpp).
#include "flexcond/import/calculix_deck.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <sys/wait.h>
#include <tuple>
#include <vector>

namespace flexcond::import {

int write_brick_link_mesh(const std::string& path, const BrickLink& l) {
  if (!(l.length > 0 && l.width > 0 && l.height > 0) || l.nx < 1 || l.ny < 1 || l.nz < 1)
    throw std::invalid_argument("flexcond: write_brick_link_mesh: sizes and element counts must be positive");
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::invalid_argument("flexcond: cannot write '" + path + "'");
  // Grid of half-element steps; C3D20 nodes are the points with at most one odd index.
  const int gx = 2 * l.nx, gy = 2 * l.ny, gz = 2 * l.nz;
  std::map<std::tuple<int, int, int>, int> id;
  std::fprintf(f, "** flexcond: C3D20 link %g x %g x %g m, %d x %d x %d elements\n*NODE\n", l.length, l.width,
               l.height, l.nx, l.ny, l.nz);
  for (int k = 0; k <= gz; ++k)
    for (int j = 0; j <= gy; ++j)
      for (int i = 0; i <= gx; ++i)
        if (i % 2 + j % 2 + k % 2 <= 1) {
          const int n = static_cast<int>(id.size()) + 1;
          id[{i, j, k}] = n;
          std::fprintf(f, "%d, %.17g, %.17g, %.17g\n", n, l.length * i / gx, l.width * (static_cast<double>(j) / gy - 0.5),
                       l.height * (static_cast<double>(k) / gz - 0.5));
        }
  // C3D20 local order: corners of the bottom then the top face, then the mid-edge nodes of the
  // bottom, top and vertical edges (offsets in half steps).
  static const std::array<std::array<int, 3>, 20> local = {{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 2},
                                                             {2, 0, 2}, {2, 2, 2}, {0, 2, 2}, {1, 0, 0}, {2, 1, 0},
                                                             {1, 2, 0}, {0, 1, 0}, {1, 0, 2}, {2, 1, 2}, {1, 2, 2},
                                                             {0, 1, 2}, {0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}}};
  std::fprintf(f, "*ELEMENT, TYPE=C3D20, ELSET=EALL\n");
  int e = 1;
  for (int ez = 0; ez < l.nz; ++ez)
    for (int ey = 0; ey < l.ny; ++ey)
      for (int ex = 0; ex < l.nx; ++ex, ++e) {
        std::fprintf(f, "%d", e);
        for (int c = 0; c < 20; ++c) {
          // At most 16 entries a line: the element and 15 nodes, a trailing comma continues it.
          std::fprintf(f, c == 0 ? ", %d" : c == 15 ? ",\n%d" : ", %d",
                       id.at({2 * ex + local[c][0], 2 * ey + local[c][1], 2 * ez + local[c][2]}));
        }
        std::fprintf(f, "\n");
      }
  auto node_set = [&](const char* name, auto&& in) {
    std::fprintf(f, "*NSET, NSET=%s\n", name);
    int count = 0;
    for (const auto& [ijk, n] : id)
      if (in(std::get<0>(ijk), std::get<1>(ijk), std::get<2>(ijk))) std::fprintf(f, "%d%s", n, ++count % 8 ? ", " : "\n");
    if (count % 8) std::fprintf(f, "\n");
  };
  node_set("ROOT", [](int i, int, int) { return i == 0; });
  node_set("TIP", [gx](int i, int, int) { return i == gx; });
  node_set("MID", [gx](int i, int, int) { return i == gx / 2; });
  std::fprintf(f, "*MATERIAL, NAME=LINK\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n%.17g\n*SOLID SECTION, ELSET=EALL, MATERIAL=LINK\n",
               l.E, l.nu, l.rho);
  if (std::fclose(f) != 0) throw std::invalid_argument("flexcond: writing '" + path + "' failed");
  return static_cast<int>(id.size());
}

void write_matrix_run(const std::string& path, const std::string& mesh) {
  std::ofstream f(path);
  if (!f) throw std::invalid_argument("flexcond: cannot write '" + path + "'");
  f << "** flexcond: the free body's mass and stiffness matrices (job.sti, job.mas, job.dof)\n"
    << "*INCLUDE, INPUT=" << mesh << "\n*STEP\n*FREQUENCY, SOLVER=MATRIXSTORAGE\n*END STEP\n";
  if (!f) throw std::invalid_argument("flexcond: writing '" + path + "' failed");
}

namespace {
/// s as one single-quoted shell word.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

void run_calculix(const std::string& ccx, const std::string& dir, const std::string& job) {
  const std::string cmd =
      "cd " + quoted(dir) + " && " + quoted(ccx) + " -i " + quoted(job) + " > " + quoted(job + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    const std::string how = rc == -1 ? "could not be started"
                            : WIFEXITED(rc) ? "exit " + std::to_string(WEXITSTATUS(rc)) +
                                                  (WEXITSTATUS(rc) == 127 ? ": not found (Debian: calculix-ccx)" : "")
                                            : "killed by a signal";
    throw std::runtime_error("flexcond: '" + ccx + " -i " + job + "' failed in " + dir + " (" + how + "); see " + dir +
                             "/" + job + ".log");
  }
}

}  // namespace flexcond::import
