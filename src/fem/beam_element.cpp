// Beam element matrices (declared in flexcond/fem/beam_element.hpp).
#include "flexcond/fem/beam_element.hpp"

#include <cmath>
#include <stdexcept>

namespace flexcond::fem {

namespace detail {
// Bending in one principal plane on the DOFs (w1, th1, w2, th2). `sign` is +1 for the x-y plane
// (v, th_z) and -1 for the x-z plane (w, th_y), where a positive th_y lowers w.
inline void add_bending(ElementMatrix& K, ElementMatrix& M, const int idx[4], double sign, double EI,
                        double phi, double rhoA, double rhoI, double L) {
  const double L2 = L * L;
  const double k = EI / (L * L2 * (1.0 + phi));
  const double kb[4][4] = {{12, 6 * L, -12, 6 * L},
                           {6 * L, (4 + phi) * L2, -6 * L, (2 - phi) * L2},
                           {-12, -6 * L, 12, -6 * L},
                           {6 * L, (2 - phi) * L2, -6 * L, (4 + phi) * L2}};
  const double p = phi, p2 = phi * phi, d = (1.0 + phi) * (1.0 + phi);
  const double m11 = 13.0 / 35 + 7 * p / 10 + p2 / 3, m12 = (11.0 / 210 + 11 * p / 120 + p2 / 24) * L;
  const double m13 = 9.0 / 70 + 3 * p / 10 + p2 / 6, m14 = -(13.0 / 420 + 3 * p / 40 + p2 / 24) * L;
  const double m22 = (1.0 / 105 + p / 60 + p2 / 120) * L2, m24 = -(1.0 / 140 + p / 60 + p2 / 120) * L2;
  const double mt[4][4] = {{m11, m12, m13, m14}, {m12, m22, -m14, m24},
                           {m13, -m14, m11, -m12}, {m14, m24, -m12, m22}};
  const double r11 = 6.0 / 5, r12 = (1.0 / 10 - p / 2) * L, r22 = (2.0 / 15 + p / 6 + p2 / 3) * L2;
  const double r24 = (-1.0 / 30 - p / 6 + p2 / 6) * L2;
  const double mr[4][4] = {{r11, r12, -r11, r12}, {r12, r22, -r12, r24},
                           {-r11, -r12, r11, -r12}, {r12, r24, -r12, r22}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      // Rows/columns 1 and 3 are rotations: flipping their sign maps the x-y plane onto x-z.
      const double s = ((i % 2) != (j % 2)) ? sign : 1.0;
      K(idx[i], idx[j]) += s * k * kb[i][j];
      M(idx[i], idx[j]) += s * (rhoA * L / d * mt[i][j] + rhoI / (d * L) * mr[i][j]);
    }
}
}  // namespace detail

LocalBeamMatrices local_beam_matrices(const Material& mat, const Section& sec, double L,
                                             const BeamOptions& opt) {
  if (!(std::isfinite(L) && L > 0.0))
    throw std::invalid_argument("flexcond: beam element length must be > 0 (zero-length element)");
  LocalBeamMatrices out;
  ElementMatrix& K = out.K;
  ElementMatrix& M = out.M;
  const double rhoA = mat.rho * sec.A;
  const bool timo = opt.theory == BeamTheory::timoshenko;
  // Shear parameters: bending about z (deflection v) shears along y, and vice versa.
  const double phi_y = timo ? 12.0 * mat.E * sec.I_z / (sec.kappa_y * mat.G * sec.A * L * L) : 0.0;
  const double phi_z = timo ? 12.0 * mat.E * sec.I_y / (sec.kappa_z * mat.G * sec.A * L * L) : 0.0;
  const double rot = opt.rotary_inertia ? 1.0 : 0.0;

  // Axial (u1, u2) and torsion (th_x1, th_x2): linear shape functions.
  const int ax[2] = {0, 6}, tor[2] = {3, 9};
  const double ka = mat.E * sec.A / L, kt = mat.G * sec.J / L;
  const double ma = rhoA * L / 6.0, mtor = mat.rho * sec.polar() * L / 6.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double s = (i == j) ? 1.0 : -1.0, c = (i == j) ? 2.0 : 1.0;
      K(ax[i], ax[j]) += s * ka;
      K(tor[i], tor[j]) += s * kt;
      M(ax[i], ax[j]) += c * ma;
      M(tor[i], tor[j]) += c * mtor;
    }
  const int xy[4] = {1, 5, 7, 11}, xz[4] = {2, 4, 8, 10};
  detail::add_bending(K, M, xy, +1.0, mat.E * sec.I_z, phi_y, rhoA, rot * mat.rho * sec.I_z, L);
  detail::add_bending(K, M, xz, -1.0, mat.E * sec.I_y, phi_z, rhoA, rot * mat.rho * sec.I_y, L);
  return out;
}

/// Rotation whose rows are the element axes (x along p1->p2, y in the plane of x and `ref`,
/// z = x cross y) expressed in global coordinates: v_local = R * v_global.
Matrix3d element_rotation(const Vector3d& p1, const Vector3d& p2, const Vector3d& ref) {
  const Vector3d d = p2 - p1;
  const double L = d.norm();
  if (!(std::isfinite(L) && L > 0.0))
    throw std::invalid_argument("flexcond: beam element length must be > 0 (zero-length element)");
  const Vector3d x = d / L;
  const Vector3d zc = x.cross(ref);
  if (!(zc.norm() > 1e-9 * ref.norm()))
    throw std::invalid_argument("flexcond: beam reference vector is parallel to the element axis");
  const Vector3d z = zc.normalized();
  const Vector3d y = z.cross(x);
  Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return R;
}

/// Element matrices in global axes: K = T^T K_local T with T = blockdiag(R, R, R, R).
LocalBeamMatrices global_beam_matrices(const Material& mat, const Section& sec,
                                              const Vector3d& p1, const Vector3d& p2,
                                              const Vector3d& ref, const BeamOptions& opt) {
  const Matrix3d R = element_rotation(p1, p2, ref);
  LocalBeamMatrices loc = local_beam_matrices(mat, sec, (p2 - p1).norm(), opt);
  ElementMatrix T = ElementMatrix::Zero();
  for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
  LocalBeamMatrices out;
  out.K = T.transpose() * loc.K * T;
  out.M = T.transpose() * loc.M * T;
  // Exact symmetry: the triple product may differ in the last bit between (i,j) and (j,i).
  out.K = (0.5 * (out.K + out.K.transpose())).eval();
  out.M = (0.5 * (out.M + out.M.transpose())).eval();
  return out;
}

}  // namespace flexcond::fem
