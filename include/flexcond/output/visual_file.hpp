#pragma once
// Reading a visual file (the set-up wing writes it: reduction/visual_export.hpp): a text file in
// the manner of a body file, hexadecimal floats, a checksum over everything:
//
//   flexcond-visual 1
//   nodes 621  modes 8  cells 80  cell_nodes 1600
//   checksum 9f3c...
//   positions ...   (3 a node)
//   modes ...       (for each node and direction, its row of the mode matrix)
//   types ...  cell_nodes ...
//   end
//
// Not for the step: it allocates. Errors name the file and the line; the mesh passed in is left
// as it was.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>

#include "flexcond/body/body_file.hpp"
#include "flexcond/output/visual_mesh.hpp"

namespace flexcond::output {

inline constexpr int visual_format_version = 1;

/// The checksum of a visual mesh's values in file order (integers as doubles).
inline std::uint64_t visual_checksum(const VisualMesh& m) {
  body::BodyChecksum c;
  for (const Vector3d& x : m.nodes) c.add(x.data(), 3);
  for (int r = 0; r < m.modes.rows(); ++r)
    for (int j = 0; j < m.modes.cols(); ++j) {
      const double v = m.modes(r, j);
      c.add(&v, 1);
    }
  for (std::uint8_t t : m.cell_types) {
    const double v = t;
    c.add(&v, 1);
  }
  for (int n : m.cell_nodes) {
    const double v = n;
    c.add(&v, 1);
  }
  return c.value;
}

/// Loads the visual file at `path` into `out`; ok, or the message (file, line, what).
inline body::BodyFileStatus load_visual_file(const char* path, VisualMesh& out) {
  body::BodyFileStatus st;
  std::FILE* f = std::fopen(path, "r");
  if (!f) {
    std::snprintf(st.message, sizeof st.message, "flexcond: cannot open visual file %s: %s", path, std::strerror(errno));
    return st;
  }
  body::detail::TokenReader in(f);
  const auto fail = [&](const std::string& what) {
    std::snprintf(st.message, sizeof st.message, "flexcond: visual file %s, line %d: %s%s%s", path, in.line(), what.c_str(),
                  in.token()[0] ? ", found " : ", found the end of the file", in.token());
    std::fclose(f);
    return st;
  };
  long version = 0, nodes = 0, modes = 0, cells = 0, cell_nodes = 0;
  const auto header = [&](const char* key, long& value) {
    return in.next() && std::strcmp(in.token(), key) == 0 && in.next() && body::detail::parse_int(in.token(), value) &&
           value >= 0;
  };
  if (!header("flexcond-visual", version)) return fail("not a flexcond visual file (expected 'flexcond-visual <version>')");
  if (version != visual_format_version) return fail("this flexcond reads visual files of version " + std::to_string(visual_format_version));
  if (!header("nodes", nodes) || !header("modes", modes) || !header("cells", cells) || !header("cell_nodes", cell_nodes))
    return fail("expected 'nodes <n> modes <n> cells <n> cell_nodes <n>'");
  // Every value takes at least two characters of the file: sizes beyond that are damage, refused
  // before anything is allocated.
  const long here = std::ftell(f);  // the reader reads through f itself: no buffer to lose
  long file_size = 0;
  if (here >= 0 && std::fseek(f, 0, SEEK_END) == 0) file_size = std::ftell(f);
  if (here < 0 || std::fseek(f, here, SEEK_SET) != 0) return fail("cannot seek in the file");
  const double values = 3.0 * static_cast<double>(nodes) * (1.0 + static_cast<double>(modes)) +
                        static_cast<double>(cells) + static_cast<double>(cell_nodes);
  if (values > static_cast<double>(file_size) / 2.0) return fail("sizes larger than the file can hold");
  std::uint64_t checksum = 0;
  if (!in.next() || std::strcmp(in.token(), "checksum") != 0 || !in.next() ||
      !body::detail::parse_checksum(in.token(), checksum))
    return fail("expected 'checksum <16 hex digits>'");
  VisualMesh m;
  m.nodes.resize(static_cast<std::size_t>(nodes));
  m.modes.resize(3 * nodes, modes);
  m.cell_types.resize(static_cast<std::size_t>(cells));
  m.cell_nodes.resize(static_cast<std::size_t>(cell_nodes));
  const auto key = [&](const char* name) { return in.next() && std::strcmp(in.token(), name) == 0; };
  const auto number = [&](double& v) { return in.next() && body::detail::parse_double(in.token(), v); };
  const auto integer = [&](long& v) { return in.next() && body::detail::parse_int(in.token(), v); };
  if (!key("positions")) return fail("expected 'positions'");
  for (Vector3d& x : m.nodes)
    for (int d = 0; d < 3; ++d)
      if (!number(x[d])) return fail("expected a node coordinate (a finite number)");
  if (!key("modes")) return fail("expected 'modes'");
  for (int r = 0; r < m.modes.rows(); ++r)
    for (int j = 0; j < m.modes.cols(); ++j)
      if (!number(m.modes(r, j))) return fail("expected a mode shape value (a finite number)");
  if (!key("types")) return fail("expected 'types'");
  for (std::uint8_t& t : m.cell_types) {
    long v = 0;
    if (!integer(v) || cell_node_count(static_cast<int>(v)) == 0) return fail("expected a VTK cell type");
    t = static_cast<std::uint8_t>(v);
  }
  if (!key("cell_nodes")) return fail("expected 'cell_nodes'");
  for (int& n : m.cell_nodes) {
    long v = 0;
    if (!integer(v) || v < 0 || v >= nodes) return fail("expected a node index of the mesh");
    n = static_cast<int>(v);
  }
  if (!key("end")) return fail("expected 'end'");
  if (in.next()) return fail("nothing may follow 'end'");
  const std::string bad = m.check();
  if (!bad.empty()) {
    std::snprintf(st.message, sizeof st.message, "flexcond: visual file %s: %s", path, bad.c_str());
    std::fclose(f);
    return st;
  }
  if (visual_checksum(m) != checksum) {
    std::snprintf(st.message, sizeof st.message,
                  "flexcond: visual file %s: checksum mismatch: the values are not those written (file changed or damaged)", path);
    std::fclose(f);
    return st;
  }
  std::fclose(f);
  out = std::move(m);
  st.ok = true;
  return st;
}

}  // namespace flexcond::output
