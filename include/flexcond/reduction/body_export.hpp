#pragma once
// Shipping a reduced body: the set-up wing writes it once, as a body file that a run-time-only
// program loads (body/body_file.hpp) or as a C++ header that holds its values as constexpr data
// (body/body_values.hpp), so the target compiles no FE, eigen-solver or set-up code. Compiled in
// flexcond::setup; the command-line front end is flexcond-reduce (tools/flexcond_reduce.cpp).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <string>

#include "flexcond/body/body_values.hpp"
#include "flexcond/body/reduced_body.hpp"

namespace flexcond::reduction {

/// Checks that every field of r has r.nm modes and every value is finite; throws
/// std::invalid_argument naming the field otherwise.
void check_reduced_body(const body::ReducedBody& r);

/// Writes r as a body file (format: body/body_file.hpp). Throws std::runtime_error naming the
/// path when it cannot be written, std::invalid_argument for an inconsistent r.
void save_body_file(const std::string& path, const body::ReducedBody& r);

/// Writes r as a C++ header declaring, in namespace `ns`:
///   inline constexpr double <name>_values[];            the values in file order
///   inline constexpr std::uint64_t <name>_checksum;     body_checksum of them
///   inline body::FlexibleBodyModel<nm, double> <name>(); the model, built from the values
/// `source` is a line of text saying what the body was made from (kept in the header's comment).
/// Throws std::invalid_argument when name is not a C++ identifier or ns not a namespace name
/// (a or a::b), std::runtime_error when the file cannot be written.
void write_body_header(const std::string& path, const body::ReducedBody& r, const std::string& name,
                       const std::string& ns, const std::string& source);

/// The set-up wing's form of a fixed-size model (the inverse of body::fixed_model).
template <int NM>
body::ReducedBody to_reduced_body(const body::FlexibleBodyModel<NM, double>& m) {
  body::ReducedBody r;
  r.nm = NM;
  r.C.resize(NM);
  r.J1.resize(NM);
  r.J2.assign(NM, body::Matrix9Xd::Zero(9, NM));
  r.H.assign(NM, body::Matrix3Xd::Zero(3, NM));
  r.M_ua = r.H0 = body::Matrix3Xd::Zero(3, NM);
  r.omega2 = r.damping = Eigen::VectorXd::Zero(NM);
  r.nodes.assign(m.nodes.size(), {Vector3d::Zero(), body::Matrix3Xd::Zero(3, NM), body::Matrix3Xd::Zero(3, NM),
                                  Matrix3d::Identity()});
  // Field by field in the one order both forms share.
  std::vector<const double*> from;
  body::for_each_body_field(m, [&](const char*, const double* p, int) { from.push_back(p); });
  std::size_t k = 0;
  body::for_each_body_field(r, [&](const char*, double* p, int n) {
    std::copy(from[k], from[k] + n, p);
    ++k;
  });
  return r;
}

}  // namespace flexcond::reduction
