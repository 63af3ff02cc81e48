// Accuracy of the first dynamic condensation on the 1 m steel link: normal modes, Craig-Bampton
// (CB) and Enhanced Craig-Bampton (ECB) against the full FE model clamped at node 0.
//
// Writes results/reduction_accuracy.csv and results/reduction_compliance.csv (relative to the
// current directory) and prints the tables, the CB/ECB error ratios, the tip compliance errors
// and the time to reduce a 2000-element version of the link. Plot: scripts/plot_reduction.gp.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "flexcond/fem/assembly.hpp"
#include "flexcond/fem/beam_mesh.hpp"
#include "flexcond/fem/material.hpp"
#include "flexcond/reduction/modal_basis.hpp"

using namespace flexcond;
using reduction::Method;

namespace {

constexpr int kReferenceNode = 0;
constexpr int kModesCompared = 8;
constexpr double kRoundoffFloor = 1e-11;  // |rel_error| below this: round-off of the reference

fem::FEModel steel_link(int n_elements) {
  const fem::Material steel = fem::Material::from_poisson(2.0e11, 0.3, 7800.0);
  const fem::Section sec = fem::Section::rectangle(0.02, 0.02);
  const fem::BeamMesh mesh = fem::straight_beam(Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0), n_elements);
  return fem::assemble(mesh, steel, sec, fem::BeamOptions{});
}

reduction::ModalBasis reduce_link(const fem::FEModel& fe, Method method, int k, int tip,
                                  reduction::EigenSolver solver = reduction::EigenSolver::automatic) {
  reduction::ReductionSpec spec;
  spec.method = method;
  spec.reference_node = kReferenceNode;
  spec.boundary_nodes = {tip};
  spec.kept_modes = k;
  spec.solver = solver;
  return reduction::reduce(fe, spec);
}

/// Diagonal compliance of one DOF represented by a modal basis: phi_row diag(1/omega^2) phi_row^T.
double modal_compliance(const reduction::ModalBasis& mb, int dof) {
  const Eigen::VectorXd p = mb.Phi.row(dof).transpose();
  const Eigen::VectorXd w = mb.omega2.cwiseInverse();
  return p.dot(w.asDiagonal() * p);
}

/// The same compliance from a direct static solve of the full model clamped at the reference node.
double static_compliance(const fem::FEModel& fe, int dof) {
  std::vector<int> free;
  for (int i = 0; i < fe.num_dofs(); ++i)
    if (i / 6 != kReferenceNode) free.push_back(i);
  const Eigen::MatrixXd K = Eigen::MatrixXd(fe.K);
  const Eigen::Index n = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd Kf(n, n);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) Kf(i, j) = K(free[i], free[j]);
    if (free[i] == dof) f[i] = 1.0;
  }
  const Eigen::VectorXd u = Kf.ldlt().solve(f);
  for (Eigen::Index i = 0; i < n; ++i)
    if (free[i] == dof) return u[i];
  return 0.0;
}

struct ModeRow {
  Method method;
  int k, mode;
  double omega_full, omega_red, rel_error;
};

}  // namespace

int main() {
  const int n_el = 20, tip = n_el;
  const fem::FEModel fe = steel_link(n_el);
  const int n_free = fe.num_dofs() - 6;  // 120: everything but the clamped reference node

  // Full reference: every mode of the model clamped at node 0, one exact dense eigen-solve.
  const reduction::ModalBasis full =
      reduce_link(fe, Method::normal_modes, n_free, tip, reduction::EigenSolver::dense);
  const Eigen::VectorXd omega_full = full.omega();

  const std::vector<Method> methods = {Method::normal_modes, Method::craig_bampton,
                                       Method::enhanced_craig_bampton};
  const std::vector<int> ks = {2, 4, 8, 16};
  const int tip_uy = 6 * tip + 1;
  const double c_full = modal_compliance(full, tip_uy);
  const double c_static = static_compliance(fe, tip_uy);

  std::vector<ModeRow> rows;
  std::vector<double> compliance_err;  // method-major, k-minor
  std::vector<double> rel1to3(methods.size() * ks.size() * 3, 0.0);
  for (std::size_t im = 0; im < methods.size(); ++im)
    for (std::size_t ik = 0; ik < ks.size(); ++ik) {
      const reduction::ModalBasis mb = reduce_link(fe, methods[im], ks[ik], tip);
      const Eigen::VectorXd omega_red = mb.omega();
      const int n_cmp = std::min(kModesCompared, mb.num_modes());
      for (int i = 0; i < n_cmp; ++i) {
        const double rel = (mb.omega2[i] - full.omega2[i]) / full.omega2[i];
        rows.push_back({methods[im], ks[ik], i + 1, omega_full[i], omega_red[i], rel});
        if (i < 3) rel1to3[(im * ks.size() + ik) * 3 + static_cast<std::size_t>(i)] = rel;
      }
      compliance_err.push_back((modal_compliance(mb, tip_uy) - c_full) / c_full);
    }

  std::filesystem::create_directories("results");
  {
    std::ofstream csv("results/reduction_accuracy.csv");
    csv << "method,k,mode,omega_full,omega_reduced,rel_error\n" << std::setprecision(17);
    for (const ModeRow& r : rows)
      csv << reduction::to_string(r.method) << ',' << r.k << ',' << r.mode << ',' << r.omega_full << ','
          << r.omega_red << ',' << r.rel_error << '\n';
    if (!csv) {
      std::cerr << "cannot write results/reduction_accuracy.csv\n";
      return 1;
    }
  }
  {
    std::ofstream csv("results/reduction_compliance.csv");
    csv << "method,k,tip_compliance_rel_error\n" << std::setprecision(17);
    for (std::size_t im = 0; im < methods.size(); ++im)
      for (std::size_t ik = 0; ik < ks.size(); ++ik)
        csv << reduction::to_string(methods[im]) << ',' << ks[ik] << ',' << compliance_err[im * ks.size() + ik] << '\n';
    if (!csv) {
      std::cerr << "cannot write results/reduction_compliance.csv\n";
      return 1;
    }
  }

  std::printf("Steel link, %d Euler-Bernoulli elements (rotary inertia), 0.02 x 0.02 m, L = 1 m; "
              "clamped at node 0, boundary node %d (tip)\n", n_el, tip);
  std::printf("Reference: all %d modes of the full model (dense eigen-solve)\n", n_free);
  std::printf("rel_error = (omega_red^2 - omega_full^2) / omega_full^2  (relative eigenvalue error)\n");
  std::printf("CB/ECB keep k fixed-interface modes + 6 boundary DOFs (k+6 modes); normal modes keep k\n\n");
  std::printf("%-7s %3s %4s %16s %16s %13s\n", "method", "k", "mode", "omega_full", "omega_reduced", "rel_error");
  for (const ModeRow& r : rows)
    std::printf("%-7s %3d %4d %16.6f %16.6f %13.4e\n", reduction::to_string(r.method), r.k, r.mode, r.omega_full,
                r.omega_red, r.rel_error);

  std::printf("\n(a) Eigenvalue error ratio CB / ECB, modes 1..3\n");
  std::printf("%3s %12s %12s %12s\n", "k", "mode 1", "mode 2", "mode 3");
  const std::size_t cb = 1, ecb = 2;
  for (std::size_t ik = 0; ik < ks.size(); ++ik) {
    std::printf("%3d", ks[ik]);
    for (std::size_t i = 0; i < 3; ++i) {
      const double e_cb = rel1to3[(cb * ks.size() + ik) * 3 + i];
      const double e_ecb = rel1to3[(ecb * ks.size() + ik) * 3 + i];
      // ECB errors near 1e-12 are the round-off of the reference solve, not a reduction error.
      std::printf(" %11.4g%c", e_cb / e_ecb, std::abs(e_ecb) < kRoundoffFloor ? '*' : ' ');
    }
    std::printf("\n");
  }
  std::printf("  * |ECB error| < %.0e: at the round-off floor of the reference, the ratio only bounds the gain\n",
              kRoundoffFloor);

  std::printf("\n(b) Tip u_y static compliance, relative error of phi_row diag(1/omega^2) phi_row^T\n");
  std::printf("    full (all %d modes) = %.10e m/N, direct static solve = %.10e m/N (diff %.2e), "
              "L^3/(3EI) = %.10e m/N\n", n_free, c_full, c_static, (c_full - c_static) / c_static,
              1.0 / (3.0 * 2.0e11 * std::pow(0.02, 4) / 12.0));
  std::printf("%-7s", "method");
  for (int k : ks) std::printf("       k = %-3d", k);
  std::printf("\n");
  for (std::size_t im = 0; im < methods.size(); ++im) {
    std::printf("%-7s", reduction::to_string(methods[im]));
    for (std::size_t ik = 0; ik < ks.size(); ++ik) std::printf(" %13.4e", compliance_err[im * ks.size() + ik]);
    std::printf("\n");
  }

  // (c) Timing of a fine mesh: 2000 elements (12006 DOFs), ECB k = 8, sparse path chosen automatically.
  const int n_big = 2000;
  const fem::FEModel big = steel_link(n_big);
  std::vector<double> secs;
  Eigen::VectorXd omega_big;
  for (int run = 0; run < 3; ++run) {
    const std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    const reduction::ModalBasis mb = reduce_link(big, Method::enhanced_craig_bampton, 8, n_big);
    const std::chrono::steady_clock::time_point t1 = std::chrono::steady_clock::now();
    secs.push_back(std::chrono::duration<double>(t1 - t0).count());
    omega_big = mb.omega();
  }
  std::vector<double> sorted = secs;
  std::sort(sorted.begin(), sorted.end());
  std::printf("\n(c) ECB, k = 8, tip boundary, %d elements (%d DOFs): reduce() wall time median of 3 = %.3f s "
              "(runs: %.3f, %.3f, %.3f s)\n", n_big, big.num_dofs(), sorted[1], secs[0], secs[1], secs[2]);
  std::printf("    its omega_1 = %.6f rad/s; 20-element full model: %.6f rad/s (eigenvalue ratio - 1 = %.2e)\n",
              omega_big[0], omega_full[0], omega_big[0] * omega_big[0] / full.omega2[0] - 1.0);
  std::printf("\nWrote results/reduction_accuracy.csv and results/reduction_compliance.csv\n");
  return 0;
}
