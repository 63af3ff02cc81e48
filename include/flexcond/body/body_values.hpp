#pragma once
// A body model as a flat list of values, field by field in one fixed order: what a body file
// stores (body/body_file.hpp) and what a generated body header holds as constexpr data
// (flexcond-reduce, reduction/body_export.hpp). The order is defined once, by for_each_body_field,
// for the step's fixed-size model and for the set-up wing's ReducedBody alike (same field names),
// so what is written from one is read into the other value for value.
#include <cstdint>
#include <cstring>

#include "flexcond/body/flexible_body_model.hpp"

namespace flexcond::body {

/// Version of the layout below; a body file or generated header of another version is refused.
inline constexpr int body_format_version = 1;

/// Calls f(name, pointer, count) for every field of a body model m (FlexibleBodyModel<NM> or
/// ReducedBody, const or not), in file order; fields without values (a rigid body's modal
/// ones) are skipped. Matrices are column-major, as Eigen stores them.
template <class Model, class F>
void for_each_body_field(Model& m, F&& f) {
  const int nm = m.nm;
  f("mass", &m.mass, 1);
  f("first_moment", m.first_moment.data(), 3);
  f("C0", m.C0.data(), 9);
  f("J0", m.J0.data(), 9);
  f("max_frequency", &m.max_frequency, 1);
  if (nm > 0) {
    f("M_ua", m.M_ua.data(), 3 * nm);
    f("H0", m.H0.data(), 3 * nm);
    f("omega2", m.omega2.data(), nm);
    f("damping", m.damping.data(), nm);
    for (int j = 0; j < nm; ++j) {
      f("C", m.C[static_cast<std::size_t>(j)].data(), 9);
      f("J1", m.J1[static_cast<std::size_t>(j)].data(), 9);
      f("J2", m.J2[static_cast<std::size_t>(j)].data(), 9 * nm);
      f("H", m.H[static_cast<std::size_t>(j)].data(), 3 * nm);
    }
  }
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    auto& node = m.nodes[k];
    f("node_s", node.s.data(), 3);
    f("node_frame", node.frame.data(), 9);
    if (nm > 0) {
      f("node_Phi", node.Phi.data(), 3 * nm);
      f("node_Psi", node.Psi.data(), 3 * nm);
    }
  }
}

/// Number of values of a body with nm modes and the given attachment nodes.
constexpr int body_value_count(int nm, int nodes) {
  return 1 + 3 + 9 + 9 + 1 + (nm > 0 ? 8 * nm + nm * (18 + 12 * nm) : 0) + nodes * (12 + 6 * nm);
}

/// FNV-1a (64 bit) over values' IEEE bit patterns, byte by byte from the least significant: the
/// same on every platform, and any changed bit changes it.
struct BodyChecksum {
  std::uint64_t value = 14695981039346656037ull;
  void add(const double* v, int count) noexcept {
    for (int i = 0; i < count; ++i) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, v + i, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        value ^= (bits >> (8 * b)) & 0xffu;
        value *= 1099511628211ull;
      }
    }
  }
};

/// The checksum of a body model's values in file order.
template <class Model>
std::uint64_t body_checksum(const Model& m) noexcept {
  BodyChecksum c;
  for_each_body_field(m, [&](const char*, const double* p, int n) { c.add(p, n); });
  return c.value;
}

/// A model with NM modes and `nodes` default attachment nodes, for its values to be filled in
/// field by field (nodes <= max_attachment_nodes).
template <int NM>
FlexibleBodyModel<NM, double> model_with_nodes(int nodes) noexcept {
  FlexibleBodyModel<NM, double> m;
  for (int k = 0; k < nodes; ++k) m.nodes.push_back({});
  return m;
}

/// The model with NM modes and `nodes` attachment nodes from its values in file order (a
/// generated body header's constexpr array). The caller guarantees the count,
/// body_value_count(NM, nodes); nodes <= max_attachment_nodes.
template <int NM>
FlexibleBodyModel<NM, double> model_from_values(const double* values, int nodes) noexcept {
  FlexibleBodyModel<NM, double> m = model_with_nodes<NM>(nodes);
  const double* v = values;
  for_each_body_field(m, [&](const char*, double* p, int n) {
    std::memcpy(p, v, sizeof(double) * static_cast<std::size_t>(n));
    v += n;
  });
  return m;
}

}  // namespace flexcond::body
