#include "optimal/time_optimal_problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cmg/attitude.h"

namespace cmgatlas {
namespace {

// Ω(ω) of Eq. 6 (row 2 corrected).
Eigen::Matrix4d omega_matrix(const Eigen::Vector3d& w) {
  Eigen::Matrix4d m;
  m << 0.0, w[2], -w[1], w[0], -w[2], 0.0, w[0], w[1], w[1], -w[0], 0.0, w[2], -w[0], -w[1], -w[2], 0.0;
  return m;
}

// M(q) with Ω(ω) q = M(q) ω.
Eigen::Matrix<double, 4, 3> rate_matrix(const Eigen::Vector4d& q) {
  Eigen::Matrix<double, 4, 3> m;
  m << q[3], -q[2], q[1], q[2], q[3], -q[0], -q[1], q[0], q[3], -q[0], -q[1], -q[2];
  return m;
}

constexpr double kC[3] = {0.0, 0.5, 1.0};                  // τ/h at the segment's start, midpoint and end
constexpr double kD1[3] = {-1.0 / 8, 0.0, 1.0 / 8};        // q_m defect: -(F_k - F_{k+1})/8
constexpr double kD2[3] = {-1.0 / 6, -4.0 / 6, -1.0 / 6};  // q defect: -(F_k + 4F_m + F_{k+1})/6

// Adds v at (i, j) of a symmetric matrix, in its lower triangle.
void add_lower(SparseAccumulator& a, int i, int j, double v) { i >= j ? a.add(i, j, v) : a.add(j, i, v); }

}  // namespace

// The defects, end rows and their derivatives for NG CMGs, in fixed-size Eigen types (no heap; for NG = 4 the
// products of the 4-CMG transcription as they were, so that the roof's solves stay bit for bit).
template <int NG>
class TranscriptionKernel {
 public:
  using Gv = Eigen::Matrix<double, NG, 1>;
  using Jac = Eigen::Matrix<double, 3, NG>;
  static constexpr int kY = NG + 5;      // y = (θp, qp, h) of one collocation point
  static constexpr int kZ = 3 * NG + 5;  // z = (θk, θ̇k, uk, T, qp): the outer variables of one point
  using MatDF = Eigen::Matrix<double, 4, kY>;
  using MatYY = Eigen::Matrix<double, kY, kY>;

  explicit TranscriptionKernel(const TimeOptimalProblem& p) : p_(p), sc_(p.s_.spacecraft), W_(p.W_) {}

  void constraints(const double* x, double* g) const;
  void jacobian(const double* x, SparseAccumulator& a) const;
  void hessian(const double* x, const double* lambda, SparseAccumulator& a) const;

 private:
  // F = (h/2) Ω(ω(θ)) q, the Hermite–Simpson term h·q̇ at one point, and its derivatives in y = (θ, q, h).
  struct PointTerm {
    Eigen::Vector4d F;
    MatDF dF;
  };
  PointTerm point_term(const Gv& th, const Eigen::Vector4d& q, double h) const;
  MatYY point_hessian(const Gv& th, const Eigen::Vector4d& q, double h, const Eigen::Vector4d& mu) const;
  // θ at collocation point p of segment k: exact (θ quadratic on the segment).
  Gv point_theta(const double* x, int k, double tau) const {
    const Eigen::Map<const Gv> th(x + p_.theta(k)), rt(x + p_.rate(k)), u(x + p_.ctl(k));
    return th + tau * rt + 0.5 * tau * tau * u;
  }
  int defect_row(int k) const { return (2 * NG + 8) * k; }
  // The steps of jacobian() and hessian(), which call them in this order (the accumulators rely on a fixed order).
  void add_linear_defect_jacobian(const double* x, int k, double h, SparseAccumulator& a) const;
  void add_collocation_jacobian(const double* x, int k, int p, double h, SparseAccumulator& a) const;
  void add_end_and_path_jacobian(const double* x, SparseAccumulator& a) const;
  void add_gimbal_defect_hessian(const double* x, const double* lambda, int k, double h, double inv_n,
                                 SparseAccumulator& a) const;
  void add_collocation_hessian(const double* x, const double* lambda, int k, int p, double h, double inv_n,
                               SparseAccumulator& a) const;
  void add_end_and_path_hessian(const double* x, const double* lambda, SparseAccumulator& a) const;

  const TimeOptimalProblem& p_;
  const Spacecraft& sc_;
  const Eigen::Matrix3d& W_;
};

template <int NG>
typename TranscriptionKernel<NG>::PointTerm TranscriptionKernel<NG>::point_term(const Gv& th, const Eigen::Vector4d& q,
                                                                                double h) const {
  const Eigen::Vector3d w = W_ * cmg_momentum(sc_, th, 1.0);
  const Eigen::Matrix4d Om = omega_matrix(w);
  const Jac A = cmg_jacobian(sc_, th);
  PointTerm pt;
  pt.F = 0.5 * h * Om * q;
  pt.dF.template block<4, NG>(0, 0) = 0.5 * h * rate_matrix(q) * W_ * A;
  pt.dF.template block<4, 4>(0, NG) = 0.5 * h * Om;
  pt.dF.col(NG + 4) = 0.5 * Om * q;
  return pt;
}

// ∇²_y of G = μᵀF (symmetric).
template <int NG>
typename TranscriptionKernel<NG>::MatYY TranscriptionKernel<NG>::point_hessian(const Gv& th, const Eigen::Vector4d& q,
                                                                               double h,
                                                                               const Eigen::Vector4d& mu) const {
  MatYY H = MatYY::Zero();
  const Eigen::Vector3d w = W_ * cmg_momentum(sc_, th, 1.0);
  const Jac A = cmg_jacobian(sc_, th);
  const Eigen::RowVector3d muMW = mu.transpose() * rate_matrix(q) * W_;
  for (int i = 0; i < NG; ++i) {
    H(i, i) = 0.5 * h * muMW.dot(cmg_second_derivative(sc_, th, i));
    const Eigen::Vector3d v = W_ * A.col(i);
    const Eigen::Vector4d d_q = 0.5 * h * omega_matrix(v).transpose() * mu;
    H.template block<4, 1>(NG, i) = d_q;
    H.template block<1, 4>(i, NG) = d_q.transpose();
    H(NG + 4, i) = H(i, NG + 4) = 0.5 * muMW.dot(A.col(i));
  }
  const Eigen::Vector4d d_qh = 0.5 * omega_matrix(w).transpose() * mu;
  H.template block<4, 1>(NG, NG + 4) = d_qh;
  H.template block<1, 4>(NG + 4, NG) = d_qh.transpose();
  return H;
}

template <int NG>
void TranscriptionKernel<NG>::constraints(const double* x, double* g) const {
  const int n = p_.n_;
  const double T = x[p_.T_index()], h = T / n;
  for (int k = 0; k < n; ++k) {
    const Eigen::Map<const Gv> th(x + p_.theta(k)), rt(x + p_.rate(k)), u(x + p_.ctl(k)), th1(x + p_.theta(k + 1)),
        rt1(x + p_.rate(k + 1));
    const Eigen::Map<const Eigen::Vector4d> qk(x + p_.quat(k)), qm(x + p_.mid(k)), q1(x + p_.quat(k + 1));
    double* r = g + defect_row(k);
    Eigen::Map<Gv> d_theta(r), d_rate(r + NG);
    Eigen::Map<Eigen::Vector4d> d_mid(r + 2 * NG), d_quat(r + 2 * NG + 4);
    d_theta = th1 - th - h * rt - 0.5 * h * h * u;
    d_rate = rt1 - rt - h * u;
    Eigen::Vector4d d1 = qm - 0.5 * (qk + q1), d2 = q1 - qk;
    const Eigen::Vector4d qkv = qk, qmv = qm, q1v = q1;
    const Eigen::Vector4d* qp[3] = {&qkv, &qmv, &q1v};
    for (int p = 0; p < 3; ++p) {
      const PointTerm pt = point_term(point_theta(x, k, kC[p] * h), *qp[p], h);
      d1 += kD1[p] * pt.F;
      d2 += kD2[p] * pt.F;
    }
    d_mid = d1;
    d_quat = d2;
  }
  int row = p_.num_defect_rows();
  const Eigen::Map<const Eigen::Vector4d> qN(x + p_.quat(n));
  Eigen::Map<Eigen::Vector3d> d_final(g + row);
  d_final = p_.L_final_ * qN;
  row += 3;
  const Eigen::Map<const Gv> thN(x + p_.theta(n));
  if (p_.s_.final_gimbals == FinalGimbals::kFree && p_.s_.final_on_pair_family) {
    const std::vector<int>& turns = p_.s_.pair_turns;
    for (size_t j = 0; j < p_.pairs_.size(); ++j)
      g[row++] = thN[p_.pairs_[j].first] + thN[p_.pairs_[j].second] - 2.0 * M_PI * (j < turns.size() ? turns[j] : 0);
  } else if (p_.s_.final_gimbals == FinalGimbals::kFree) {
    Eigen::Map<Eigen::Vector3d> d_momentum(g + row);
    d_momentum = cmg_momentum(sc_, thN, 1.0);
    row += 3;
  }
  if (p_.s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector3d h0 = cmg_momentum(sc_, Eigen::Map<const Gv>(x + p_.theta(k)), 1.0);
      g[row++] = p_.e1_.dot(h0);
      g[row++] = p_.e2_.dot(h0);
    }
  }
}

template <int NG>
void TranscriptionKernel<NG>::jacobian(const double* x, SparseAccumulator& a) const {
  const double T = x[p_.T_index()], h = T / p_.n_;
  for (int k = 0; k < p_.n_; ++k) {
    add_linear_defect_jacobian(x, k, h, a);
    for (int p = 0; p < 3; ++p) add_collocation_jacobian(x, k, p, h, a);
  }
  add_end_and_path_jacobian(x, a);
}

// Segment k's θ, θ̇ defects (exact integration) and the linear parts of its q_m, q defects.
template <int NG>
void TranscriptionKernel<NG>::add_linear_defect_jacobian(const double* x, int k, double h, SparseAccumulator& a) const {
  const Eigen::Map<const Gv> rt(x + p_.rate(k)), u(x + p_.ctl(k));
  const int r = defect_row(k), n = p_.n_, iT = p_.T_index();
  // One loop over the gimbals and the quaternion's components together: for 4 CMGs the entries (and so the
  // accumulator's slots) in the order of the 4-CMG transcription.
  for (int i = 0; i < std::max(NG, 4); ++i) {
    if (i < NG) {
      a.add(r + i, p_.theta(k + 1) + i, 1.0);
      a.add(r + i, p_.theta(k) + i, -1.0);
      a.add(r + i, p_.rate(k) + i, -h);
      a.add(r + i, p_.ctl(k) + i, -0.5 * h * h);
      a.add(r + i, iT, (-rt[i] - h * u[i]) / n);
      a.add(r + NG + i, p_.rate(k + 1) + i, 1.0);
      a.add(r + NG + i, p_.rate(k) + i, -1.0);
      a.add(r + NG + i, p_.ctl(k) + i, -h);
      a.add(r + NG + i, iT, -u[i] / n);
    }
    if (i < 4) {
      a.add(r + 2 * NG + i, p_.mid(k) + i, 1.0);
      a.add(r + 2 * NG + i, p_.quat(k) + i, -0.5);
      a.add(r + 2 * NG + i, p_.quat(k + 1) + i, -0.5);
      a.add(r + 2 * NG + 4 + i, p_.quat(k + 1) + i, 1.0);
      a.add(r + 2 * NG + 4 + i, p_.quat(k) + i, -1.0);
    }
  }
}

// The Hermite–Simpson term F of collocation point p (start, midpoint, end) of segment k in its q_m and q defects.
template <int NG>
void TranscriptionKernel<NG>::add_collocation_jacobian(const double* x, int k, int p, double h,
                                                       SparseAccumulator& a) const {
  const Eigen::Map<const Gv> rt(x + p_.rate(k)), u(x + p_.ctl(k));
  const int r = defect_row(k) + 2 * NG, n = p_.n_;
  const int qidx[3] = {p_.quat(k), p_.mid(k), p_.quat(k + 1)};
  const double c = kC[p], tau = c * h;
  const Eigen::Map<const Eigen::Vector4d> qp(x + qidx[p]);
  const PointTerm pt = point_term(point_theta(x, k, tau), qp, h);
  // dF/dz = dF/dθp ∂θp/∂z + dF/dq + dF/dh ∂h/∂T.
  const Eigen::Matrix<double, 4, NG> dth = pt.dF.template block<4, NG>(0, 0);
  const Gv dthp_dT = (c * rt + c * c * h * u) / n;
  const Eigen::Vector4d dT = dth * dthp_dT + pt.dF.col(NG + 4) / n;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < std::max(NG, 4); ++i) {  // gimbals and quaternion together, as add_linear_defect_jacobian
      for (int d = 0; d < 2; ++d) {
        const double coef = d == 0 ? kD1[p] : kD2[p];
        if (coef == 0.0) continue;
        const int row = r + 4 * d + j;
        if (i < NG) {
          a.add(row, p_.theta(k) + i, coef * dth(j, i));
          a.add(row, p_.rate(k) + i, coef * dth(j, i) * tau);
          a.add(row, p_.ctl(k) + i, coef * dth(j, i) * 0.5 * tau * tau);
        }
        if (i < 4) a.add(row, qidx[p] + i, coef * pt.dF(j, NG + i));
      }
    }
    for (int d = 0; d < 2; ++d) {
      const double coef = d == 0 ? kD1[p] : kD2[p];
      if (coef != 0.0) a.add(r + 4 * d + j, p_.T_index(), coef * dT[j]);
    }
  }
}

// The final attitude rows, the final momentum or pair rows (free final gimbals) and the eigen-axis path rows.
template <int NG>
void TranscriptionKernel<NG>::add_end_and_path_jacobian(const double* x, SparseAccumulator& a) const {
  const int n = p_.n_;
  int row = p_.num_defect_rows();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) a.add(row + j, p_.quat(n) + i, p_.L_final_(j, i));
  row += 3;
  if (p_.s_.final_gimbals == FinalGimbals::kFree && p_.s_.final_on_pair_family) {
    for (const auto& [i, j] : p_.pairs_) a.add(row, p_.theta(n) + i, 1.0), a.add(row++, p_.theta(n) + j, 1.0);
  } else if (p_.s_.final_gimbals == FinalGimbals::kFree) {
    const Jac A = cmg_jacobian(sc_, Eigen::Map<const Gv>(x + p_.theta(n)));
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < NG; ++i) a.add(row + j, p_.theta(n) + i, A(j, i));
    row += 3;
  }
  if (p_.s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n; ++k) {
      const Jac A = cmg_jacobian(sc_, Eigen::Map<const Gv>(x + p_.theta(k)));
      for (int i = 0; i < NG; ++i) {
        a.add(row, p_.theta(k) + i, p_.e1_.dot(A.col(i)));
        a.add(row + 1, p_.theta(k) + i, p_.e2_.dot(A.col(i)));
      }
      row += 2;
    }
  }
}

template <int NG>
void TranscriptionKernel<NG>::hessian(const double* x, const double* lambda, SparseAccumulator& a) const {
  const int n = p_.n_;
  const double T = x[p_.T_index()], h = T / n, inv_n = 1.0 / n;
  for (int k = 0; k < n; ++k) {
    add_gimbal_defect_hessian(x, lambda, k, h, inv_n, a);
    for (int p = 0; p < 3; ++p) add_collocation_hessian(x, lambda, k, p, h, inv_n, a);
  }
  add_end_and_path_hessian(x, lambda, a);
}

// Segment k's θ, θ̇ defects weighted by their multipliers: bilinear in T and (θ̇k, uk).
template <int NG>
void TranscriptionKernel<NG>::add_gimbal_defect_hessian(const double* x, const double* lambda, int k, double h,
                                                        double inv_n, SparseAccumulator& a) const {
  const Eigen::Map<const Gv> u(x + p_.ctl(k));
  const double* lam = lambda + defect_row(k);
  const int iT = p_.T_index();
  for (int i = 0; i < NG; ++i) {
    add_lower(a, iT, p_.rate(k) + i, -lam[i] * inv_n);
    add_lower(a, iT, p_.ctl(k) + i, -lam[i] * h * inv_n - lam[NG + i] * inv_n);
    add_lower(a, iT, iT, -lam[i] * u[i] * inv_n * inv_n);
  }
}

// μᵀF of collocation point p of segment k, μ its share of the q_m and q defects' multipliers, by the chain rule
// through y = (θp, qp, h).
template <int NG>
void TranscriptionKernel<NG>::add_collocation_hessian(const double* x, const double* lambda, int k, int p, double h,
                                                      double inv_n, SparseAccumulator& a) const {
  const Eigen::Map<const Gv> rt(x + p_.rate(k)), u(x + p_.ctl(k));
  const double* lam = lambda + defect_row(k);
  const Eigen::Map<const Eigen::Vector4d> l1(lam + 2 * NG), l2(lam + 2 * NG + 4);
  const int qidx[3] = {p_.quat(k), p_.mid(k), p_.quat(k + 1)};
  const double c = kC[p], tau = c * h;
  const Eigen::Vector4d mu = kD1[p] * l1 + kD2[p] * l2;
  const Gv thp = point_theta(x, k, tau);
  const Eigen::Map<const Eigen::Vector4d> qp(x + qidx[p]);
  const MatYY Hy = point_hessian(thp, qp, h, mu);
  const Eigen::Matrix<double, 1, NG> g_theta = mu.transpose() * point_term(thp, qp, h).dF.template block<4, NG>(0, 0);
  // Local outer variables z = (θk, θ̇k, uk, T, qp) at 0, NG, 2 NG, 3 NG, 3 NG + 1; Jy maps z to y = (θp, qp, h).
  constexpr int iT = 3 * NG;
  Eigen::Matrix<double, kY, kZ> Jy = Eigen::Matrix<double, kY, kZ>::Zero();
  for (int i = 0; i < NG; ++i) {
    Jy(i, i) = 1.0;
    Jy(i, NG + i) = tau;
    Jy(i, 2 * NG + i) = 0.5 * tau * tau;
    Jy(i, iT) = (c * rt[i] + c * c * h * u[i]) * inv_n;
  }
  for (int i = 0; i < 4; ++i) Jy(NG + i, iT + 1 + i) = 1.0;
  Jy(NG + 4, iT) = inv_n;
  Eigen::Matrix<double, kZ, kZ> Hz = Jy.transpose() * Hy * Jy;
  for (int i = 0; i < NG; ++i) {  // second derivatives of θp,i in z
    Hz(iT, NG + i) += g_theta[i] * c * inv_n;
    Hz(NG + i, iT) += g_theta[i] * c * inv_n;
    Hz(iT, 2 * NG + i) += g_theta[i] * c * c * h * inv_n;
    Hz(2 * NG + i, iT) += g_theta[i] * c * c * h * inv_n;
    Hz(iT, iT) += g_theta[i] * c * c * u[i] * inv_n * inv_n;
  }
  int gz[kZ];
  for (int i = 0; i < NG; ++i) {
    gz[i] = p_.theta(k) + i;
    gz[NG + i] = p_.rate(k) + i;
    gz[2 * NG + i] = p_.ctl(k) + i;
  }
  for (int i = 0; i < 4; ++i) gz[iT + 1 + i] = qidx[p] + i;
  gz[iT] = p_.T_index();
  for (int i = 0; i < kZ; ++i)
    for (int j = 0; j <= i; ++j) add_lower(a, gz[i], gz[j], Hz(i, j));
}

// The final momentum rows (free final gimbals) and the eigen-axis path rows weighted by their multipliers.
template <int NG>
void TranscriptionKernel<NG>::add_end_and_path_hessian(const double* x, const double* lambda,
                                                       SparseAccumulator& a) const {
  const int n = p_.n_;
  int row = p_.num_defect_rows() + 3;
  if (p_.s_.final_gimbals == FinalGimbals::kFree && p_.s_.final_on_pair_family) {
    row += static_cast<int>(p_.pairs_.size());  // linear rows
  } else if (p_.s_.final_gimbals == FinalGimbals::kFree) {
    const Eigen::Map<const Eigen::Vector3d> l(lambda + row);
    const Eigen::Map<const Gv> thN(x + p_.theta(n));
    for (int i = 0; i < NG; ++i)
      add_lower(a, p_.theta(n) + i, p_.theta(n) + i, l.dot(cmg_second_derivative(sc_, thN, i)));
    row += 3;
  }
  if (p_.s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector3d l = lambda[row] * p_.e1_ + lambda[row + 1] * p_.e2_;
      const Eigen::Map<const Gv> thk(x + p_.theta(k));
      for (int i = 0; i < NG; ++i)
        add_lower(a, p_.theta(k) + i, p_.theta(k) + i, l.dot(cmg_second_derivative(sc_, thk, i)));
      row += 2;
    }
  }
}

namespace {

// Calls f with the kernel for the problem's number of CMGs (3 to 8).
template <class F>
void with_kernel(const TimeOptimalProblem& p, const F& f) {
  switch (p.gimbals()) {
    case 3:
      return f(TranscriptionKernel<3>(p));
    case 4:
      return f(TranscriptionKernel<4>(p));
    case 5:
      return f(TranscriptionKernel<5>(p));
    case 6:
      return f(TranscriptionKernel<6>(p));
    case 7:
      return f(TranscriptionKernel<7>(p));
    case 8:
      return f(TranscriptionKernel<8>(p));
    default:
      assert(false && "TimeOptimalProblem: an array of 3 to 8 CMGs");
  }
}

}  // namespace

TimeOptimalProblem::TimeOptimalProblem(const TranscriptionSetup& setup, std::vector<double> x0)
    : s_(setup), n_(setup.segments), m_(setup.spacecraft.array.size()), x0_(std::move(x0)) {
  assert(n_ >= 2 && m_ >= 3 && m_ <= 8 && static_cast<int>(x0_.size()) == num_variables());
  assert(s_.spacecraft.theta0_rad.size() == m_);
  pairs_ = s_.spacecraft.array.cancelling_pairs();
  W_ = -s_.spacecraft.hw_Nms * s_.spacecraft.J_kgm2.inverse();
  q_f_ = quaternion_from_axis_angle(s_.axis, s_.angle_rad);
  // vec(p ⊗ q) with p = q_f† = (-v_f, s_f): s_p q_v + q_s p_v + p_v × q_v.
  const Eigen::Vector3d pv = -q_f_.head<3>();
  const double ps = q_f_[3];
  Eigen::Matrix3d cross;
  cross << 0.0, -pv[2], pv[1], pv[2], 0.0, -pv[0], -pv[1], pv[0], 0.0;
  L_final_.block<3, 3>(0, 0) = ps * Eigen::Matrix3d::Identity() + cross;
  L_final_.col(3) = pv;
  if (s_.path == PathConstraint::kEigenaxis) {
    // The final attitude rows about the axis and off it (see TranscriptionSetup::attitude_off_axis_band).
    Eigen::Matrix3d basis;
    basis.row(0) = s_.axis.transpose();
    basis.row(1) = s_.axis.unitOrthogonal().transpose();
    basis.row(2) = s_.axis.cross(s_.axis.unitOrthogonal()).transpose();
    L_final_ = basis * L_final_;
  }
  const Eigen::Vector3d Ja = (s_.spacecraft.J_kgm2 * s_.axis).normalized();
  e1_ = Ja.unitOrthogonal();
  e2_ = Ja.cross(e1_);
  if (!s_.rate_reference.empty()) assert(static_cast<int>(s_.rate_reference.size()) == n_ + 1);
}

int TimeOptimalProblem::end_gimbal_rows() const {
  if (s_.final_gimbals != FinalGimbals::kFree) return 0;
  return s_.final_on_pair_family ? static_cast<int>(pairs_.size()) : 3;
}

int TimeOptimalProblem::num_constraints() const {
  int m = num_defect_rows() + 3 + end_gimbal_rows();
  if (s_.path == PathConstraint::kEigenaxis) m += 2 * (n_ - 1);
  return m;
}

void TimeOptimalProblem::bounds(std::vector<double>& xl, std::vector<double>& xu, std::vector<double>& gl,
                                std::vector<double>& gu) const {
  const Spacecraft& sc = s_.spacecraft;
  const int nv = num_variables();
  xl.assign(nv, -1.5);
  xu.assign(nv, 1.5);  // quaternion components
  for (int k = 0; k <= n_; ++k) {
    for (int i = 0; i < m_; ++i) {
      xl[theta(k) + i] = sc.theta0_rad[i] - 3.0 * M_PI;
      xu[theta(k) + i] = sc.theta0_rad[i] + 3.0 * M_PI;
      xl[rate(k) + i] = -sc.gimbal_rate_max_rad_s;
      xu[rate(k) + i] = sc.gimbal_rate_max_rad_s;
    }
  }
  for (int k = 0; k < n_; ++k) {
    for (int i = 0; i < m_; ++i)
      xl[ctl(k) + i] = -sc.gimbal_accel_max_rad_s2, xu[ctl(k) + i] = sc.gimbal_accel_max_rad_s2;
  }
  for (int i = 0; i < m_; ++i) {
    xl[theta(0) + i] = xu[theta(0) + i] = sc.theta0_rad[i];
    xl[rate(0) + i] = xu[rate(0) + i] = 0.0;
    xl[rate(n_) + i] = xu[rate(n_) + i] = 0.0;
    if (s_.final_gimbals == FinalGimbals::kInitial) xl[theta(n_) + i] = xu[theta(n_) + i] = sc.theta0_rad[i];
  }
  for (int i = 0; i < 4; ++i) xl[quat(0) + i] = xu[quat(0) + i] = i == 3 ? 1.0 : 0.0;
  xl[T_index()] = s_.T_min_s;
  xu[T_index()] = s_.T_max_s;
  gl.assign(num_constraints(), 0.0);
  gu.assign(num_constraints(), 0.0);
  if (s_.path == PathConstraint::kEigenaxis) {  // the off-axis attitude rows follow the defects; the path rows last
    for (int r = num_defect_rows() + 1; r < num_defect_rows() + 3; ++r)
      gl[r] = -s_.attitude_off_axis_band, gu[r] = s_.attitude_off_axis_band;
    for (int r = num_constraints() - 2 * (n_ - 1); r < num_constraints(); ++r)
      gl[r] = -s_.path_tolerance, gu[r] = s_.path_tolerance;
  }
}

bool TimeOptimalProblem::scaling(double& objective_scale, std::vector<double>& x_scale,
                                 std::vector<double>& g_scale) const {
  const Spacecraft& sc = s_.spacecraft;
  const double tau = std::sqrt(s_.T_min_s * s_.T_max_s);
  const double per_rate = 1.0 / sc.gimbal_rate_max_rad_s, per_accel = 1.0 / sc.gimbal_accel_max_rad_s2;
  const double per_time = 1.0 / tau;
  // Within a decade of 1 IPOPT's own (gradient-based) scaling solves these problems; beyond, the variables' spread
  // of magnitudes made MUMPS's factorisation need up to 50 times its estimated workspace (issue 30).
  constexpr double kUnscaledDecade = 10.0;
  const bool unscaled =
      std::max({per_rate, per_accel, per_time, 1.0 / per_rate, 1.0 / per_accel, 1.0 / per_time}) <= kUnscaledDecade;
  if (unscaled || !std::isfinite(tau) || !(tau > 0.0)) return false;
  x_scale.assign(num_variables(), 1.0);
  for (int k = 0; k <= n_; ++k)
    for (int i = 0; i < m_; ++i) x_scale[rate(k) + i] = per_rate;
  for (int k = 0; k < n_; ++k)
    for (int i = 0; i < m_; ++i) x_scale[ctl(k) + i] = per_accel;
  x_scale[T_index()] = per_time;
  g_scale.assign(num_constraints(), 1.0);
  for (int k = 0; k < n_; ++k)
    for (int i = 0; i < m_; ++i) g_scale[(2 * m_ + 8) * k + m_ + i] = per_rate;  // the θ̇ defects [rad/s]
  objective_scale =
      s_.rate_reference.empty() ? per_time : per_time * per_rate * per_rate;  // T [s], or Σ w ‖Δθ̇‖² [rad²/s]
  return true;
}

void TimeOptimalProblem::weights(double T, std::vector<double>& w) const {
  const double h = T / n_;
  w.assign(n_ + 1, h);
  w.front() = w.back() = 0.5 * h;
}

double TimeOptimalProblem::objective(const double* x) const {
  if (s_.rate_reference.empty()) return x[T_index()];
  std::vector<double> w;
  weights(x[T_index()], w);
  double f = 0.0;
  for (int k = 0; k <= n_; ++k)
    for (int i = 0; i < m_; ++i) f += w[k] * std::pow(x[rate(k) + i] - s_.rate_reference[k][i], 2);
  return f;
}

void TimeOptimalProblem::objective_gradient(const double* x, double* grad) const {
  for (int i = 0; i < num_variables(); ++i) grad[i] = 0.0;
  if (s_.rate_reference.empty()) {
    grad[T_index()] = 1.0;
    return;
  }
  std::vector<double> w;
  weights(x[T_index()], w);
  for (int k = 0; k <= n_; ++k) {
    for (int i = 0; i < m_; ++i) {
      const double d = x[rate(k) + i] - s_.rate_reference[k][i];
      grad[rate(k) + i] = 2.0 * w[k] * d;
      grad[T_index()] += (w[k] / x[T_index()]) * d * d;  // w ∝ T
    }
  }
}

void TimeOptimalProblem::constraints(const double* x, double* g) const {
  with_kernel(*this, [&](const auto& kernel) { kernel.constraints(x, g); });
}

void TimeOptimalProblem::jacobian(const double* x, SparseAccumulator& a) const {
  with_kernel(*this, [&](const auto& kernel) { kernel.jacobian(x, a); });
}

void TimeOptimalProblem::hessian(const double* x, double sigma, const double* lambda, SparseAccumulator& a) const {
  if (!s_.rate_reference.empty()) add_objective_hessian(x, sigma, a);
  with_kernel(*this, [&](const auto& kernel) { kernel.hessian(x, lambda, a); });
}

// σ ∇² of the rate-tracking objective (the weights are ∝ T).
void TimeOptimalProblem::add_objective_hessian(const double* x, double sigma, SparseAccumulator& a) const {
  const double T = x[T_index()];
  std::vector<double> w;
  weights(T, w);
  for (int k = 0; k <= n_; ++k) {
    for (int i = 0; i < m_; ++i) {
      const double d = x[rate(k) + i] - s_.rate_reference[k][i];
      add_lower(a, rate(k) + i, rate(k) + i, sigma * 2.0 * w[k]);
      add_lower(a, T_index(), rate(k) + i, sigma * 2.0 * (w[k] / T) * d);
    }
  }
}

}  // namespace cmgatlas
