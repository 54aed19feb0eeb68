#include "optimal/time_optimal_problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cmg/attitude.h"
#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat49 = Eigen::Matrix<double, 4, 9>;
using Mat99 = Eigen::Matrix<double, 9, 9>;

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

// F = (h/2) Ω(ω(θ)) q, the Hermite–Simpson term h·q̇ at one point, and its derivatives in y = (θ, q, h).
struct PointTerm {
  Eigen::Vector4d F;
  Mat49 dF;
};

PointTerm point_term(const Spacecraft& sc, const Eigen::Matrix3d& W, const Vector4d& th, const Eigen::Vector4d& q,
                     double h) {
  const Eigen::Vector3d w = W * cmg_momentum(sc, th, 1.0);
  const Eigen::Matrix4d Om = omega_matrix(w);
  PointTerm p;
  p.F = 0.5 * h * Om * q;
  p.dF.block<4, 4>(0, 0) = 0.5 * h * rate_matrix(q) * W * cmg_jacobian(sc, th);
  p.dF.block<4, 4>(0, 4) = 0.5 * h * Om;
  p.dF.col(8) = 0.5 * Om * q;
  return p;
}

// ∇²_y of G = μᵀF (symmetric 9×9).
Mat99 point_hessian(const Spacecraft& sc, const Eigen::Matrix3d& W, const Vector4d& th, const Eigen::Vector4d& q,
                    double h, const Eigen::Vector4d& mu) {
  Mat99 H = Mat99::Zero();
  const Eigen::Vector3d w = W * cmg_momentum(sc, th, 1.0);
  const Matrix34d A = cmg_jacobian(sc, th);
  const Eigen::RowVector3d muMW = mu.transpose() * rate_matrix(q) * W;
  for (int i = 0; i < 4; ++i) {
    H(i, i) = 0.5 * h * muMW.dot(cmg_second_derivative(sc, th, i));
    const Eigen::Vector3d v = W * A.col(i);
    const Eigen::Vector4d d_q = 0.5 * h * omega_matrix(v).transpose() * mu;
    H.block<4, 1>(4, i) = d_q;
    H.block<1, 4>(i, 4) = d_q.transpose();
    H(8, i) = H(i, 8) = 0.5 * muMW.dot(A.col(i));
  }
  const Eigen::Vector4d d_qh = 0.5 * omega_matrix(w).transpose() * mu;
  H.block<4, 1>(4, 8) = d_qh;
  H.block<1, 4>(8, 4) = d_qh.transpose();
  return H;
}

constexpr double kC[3] = {0.0, 0.5, 1.0};                  // τ/h at the segment's start, midpoint and end
constexpr double kD1[3] = {-1.0 / 8, 0.0, 1.0 / 8};        // q_m defect: -(F_k - F_{k+1})/8
constexpr double kD2[3] = {-1.0 / 6, -4.0 / 6, -1.0 / 6};  // q defect: -(F_k + 4F_m + F_{k+1})/6

// Adds v at (i, j) of a symmetric matrix, in its lower triangle.
void add_lower(SparseAccumulator& a, int i, int j, double v) { i >= j ? a.add(i, j, v) : a.add(j, i, v); }

}  // namespace

TimeOptimalProblem::TimeOptimalProblem(const TranscriptionSetup& setup, std::vector<double> x0)
    : s_(setup), n_(setup.segments), x0_(std::move(x0)) {
  assert(n_ >= 2 && static_cast<int>(x0_.size()) == num_variables());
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

int TimeOptimalProblem::num_constraints() const {
  int m = 16 * n_ + 3;
  if (s_.final_gimbals == FinalGimbals::kFree) m += s_.final_on_pair_family ? 2 : 3;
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
    for (int i = 0; i < 4; ++i) {
      xl[theta(k) + i] = sc.theta0_rad[i] - 3.0 * M_PI;
      xu[theta(k) + i] = sc.theta0_rad[i] + 3.0 * M_PI;
      xl[rate(k) + i] = -sc.gimbal_rate_max_rad_s;
      xu[rate(k) + i] = sc.gimbal_rate_max_rad_s;
    }
  }
  for (int k = 0; k < n_; ++k) {
    for (int i = 0; i < 4; ++i)
      xl[ctl(k) + i] = -sc.gimbal_accel_max_rad_s2, xu[ctl(k) + i] = sc.gimbal_accel_max_rad_s2;
  }
  for (int i = 0; i < 4; ++i) {
    xl[theta(0) + i] = xu[theta(0) + i] = sc.theta0_rad[i];
    xl[rate(0) + i] = xu[rate(0) + i] = 0.0;
    xl[quat(0) + i] = xu[quat(0) + i] = i == 3 ? 1.0 : 0.0;
    xl[rate(n_) + i] = xu[rate(n_) + i] = 0.0;
    if (s_.final_gimbals == FinalGimbals::kInitial) xl[theta(n_) + i] = xu[theta(n_) + i] = sc.theta0_rad[i];
  }
  xl[T_index()] = s_.T_min_s;
  xu[T_index()] = s_.T_max_s;
  gl.assign(num_constraints(), 0.0);
  gu.assign(num_constraints(), 0.0);
  if (s_.path == PathConstraint::kEigenaxis) {  // the off-axis attitude rows follow the defects; the path rows last
    for (int r = 16 * n_ + 1; r < 16 * n_ + 3; ++r)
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
    for (int i = 0; i < 4; ++i) x_scale[rate(k) + i] = per_rate;
  for (int k = 0; k < n_; ++k)
    for (int i = 0; i < 4; ++i) x_scale[ctl(k) + i] = per_accel;
  x_scale[T_index()] = per_time;
  g_scale.assign(num_constraints(), 1.0);
  for (int k = 0; k < n_; ++k)
    for (int i = 0; i < 4; ++i) g_scale[16 * k + 4 + i] = per_rate;  // the θ̇ defects [rad/s]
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
    for (int i = 0; i < 4; ++i) f += w[k] * std::pow(x[rate(k) + i] - s_.rate_reference[k][i], 2);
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
    for (int i = 0; i < 4; ++i) {
      const double d = x[rate(k) + i] - s_.rate_reference[k][i];
      grad[rate(k) + i] = 2.0 * w[k] * d;
      grad[T_index()] += (w[k] / x[T_index()]) * d * d;  // w ∝ T
    }
  }
}

void TimeOptimalProblem::constraints(const double* x, double* g) const {
  const double T = x[T_index()], h = T / n_;
  for (int k = 0; k < n_; ++k) {
    const Eigen::Map<const Vector4d> th(x + theta(k)), rt(x + rate(k)), u(x + ctl(k)), th1(x + theta(k + 1)),
        rt1(x + rate(k + 1)), qk(x + quat(k)), qm(x + mid(k)), q1(x + quat(k + 1));
    double* r = g + 16 * k;
    Eigen::Map<Vector4d> d_theta(r), d_rate(r + 4), d_mid(r + 8), d_quat(r + 12);
    d_theta = th1 - th - h * rt - 0.5 * h * h * u;
    d_rate = rt1 - rt - h * u;
    Eigen::Vector4d d1 = qm - 0.5 * (qk + q1), d2 = q1 - qk;
    const Eigen::Vector4d qkv = qk, qmv = qm, q1v = q1;
    const Eigen::Vector4d* qp[3] = {&qkv, &qmv, &q1v};
    for (int p = 0; p < 3; ++p) {
      const double tau = kC[p] * h;
      const Vector4d thp = th + tau * rt + 0.5 * tau * tau * u;
      const PointTerm pt = point_term(s_.spacecraft, W_, thp, *qp[p], h);
      d1 += kD1[p] * pt.F;
      d2 += kD2[p] * pt.F;
    }
    d_mid = d1;
    d_quat = d2;
  }
  int row = 16 * n_;
  const Eigen::Map<const Eigen::Vector4d> qN(x + quat(n_));
  Eigen::Map<Eigen::Vector3d> d_final(g + row);
  d_final = L_final_ * qN;
  row += 3;
  if (s_.final_gimbals == FinalGimbals::kFree && s_.final_on_pair_family) {
    g[row++] = x[theta(n_)] + x[theta(n_) + 2] - 2.0 * M_PI * s_.pair_turns[0];
    g[row++] = x[theta(n_) + 1] + x[theta(n_) + 3] - 2.0 * M_PI * s_.pair_turns[1];
  } else if (s_.final_gimbals == FinalGimbals::kFree) {
    Eigen::Map<Eigen::Vector3d> d_momentum(g + row);
    d_momentum = cmg_momentum(s_.spacecraft, Eigen::Map<const Vector4d>(x + theta(n_)), 1.0);
    row += 3;
  }
  if (s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n_; ++k) {
      const Eigen::Vector3d h0 = cmg_momentum(s_.spacecraft, Eigen::Map<const Vector4d>(x + theta(k)), 1.0);
      g[row++] = e1_.dot(h0);
      g[row++] = e2_.dot(h0);
    }
  }
}

void TimeOptimalProblem::jacobian(const double* x, SparseAccumulator& a) const {
  const double T = x[T_index()], h = T / n_;
  for (int k = 0; k < n_; ++k) {
    add_linear_defect_jacobian(x, k, h, a);
    for (int p = 0; p < 3; ++p) add_collocation_jacobian(x, k, p, h, a);
  }
  add_end_and_path_jacobian(x, a);
}

// Segment k's θ, θ̇ defects (exact integration) and the linear parts of its q_m, q defects.
void TimeOptimalProblem::add_linear_defect_jacobian(const double* x, int k, double h, SparseAccumulator& a) const {
  const Eigen::Map<const Vector4d> rt(x + rate(k)), u(x + ctl(k));
  const int r = 16 * k;
  for (int i = 0; i < 4; ++i) {
    a.add(r + i, theta(k + 1) + i, 1.0);
    a.add(r + i, theta(k) + i, -1.0);
    a.add(r + i, rate(k) + i, -h);
    a.add(r + i, ctl(k) + i, -0.5 * h * h);
    a.add(r + i, T_index(), (-rt[i] - h * u[i]) / n_);
    a.add(r + 4 + i, rate(k + 1) + i, 1.0);
    a.add(r + 4 + i, rate(k) + i, -1.0);
    a.add(r + 4 + i, ctl(k) + i, -h);
    a.add(r + 4 + i, T_index(), -u[i] / n_);
    a.add(r + 8 + i, mid(k) + i, 1.0);
    a.add(r + 8 + i, quat(k) + i, -0.5);
    a.add(r + 8 + i, quat(k + 1) + i, -0.5);
    a.add(r + 12 + i, quat(k + 1) + i, 1.0);
    a.add(r + 12 + i, quat(k) + i, -1.0);
  }
}

// The Hermite–Simpson term F of collocation point p (start, midpoint, end) of segment k in its q_m and q defects.
void TimeOptimalProblem::add_collocation_jacobian(const double* x, int k, int p, double h, SparseAccumulator& a) const {
  const Eigen::Map<const Vector4d> th(x + theta(k)), rt(x + rate(k)), u(x + ctl(k));
  const int r = 16 * k;
  const int qidx[3] = {quat(k), mid(k), quat(k + 1)};
  const double c = kC[p], tau = c * h;
  const Vector4d thp = th + tau * rt + 0.5 * tau * tau * u;
  const Eigen::Map<const Eigen::Vector4d> qp(x + qidx[p]);
  const PointTerm pt = point_term(s_.spacecraft, W_, thp, qp, h);
  // dF/dz = dF/dθp ∂θp/∂z + dF/dq + dF/dh ∂h/∂T.
  const Eigen::Matrix4d dth = pt.dF.block<4, 4>(0, 0);
  const Eigen::Vector4d dthp_dT = (c * rt + c * c * h * u) / n_;
  const Eigen::Vector4d dT = dth * dthp_dT + pt.dF.col(8) / n_;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      for (int d = 0; d < 2; ++d) {
        const double coef = d == 0 ? kD1[p] : kD2[p];
        if (coef == 0.0) continue;
        const int row = r + 8 + 4 * d + j;
        a.add(row, theta(k) + i, coef * dth(j, i));
        a.add(row, rate(k) + i, coef * dth(j, i) * tau);
        a.add(row, ctl(k) + i, coef * dth(j, i) * 0.5 * tau * tau);
        a.add(row, qidx[p] + i, coef * pt.dF(j, 4 + i));
      }
    }
    for (int d = 0; d < 2; ++d) {
      const double coef = d == 0 ? kD1[p] : kD2[p];
      if (coef != 0.0) a.add(r + 8 + 4 * d + j, T_index(), coef * dT[j]);
    }
  }
}

// The final attitude rows, the final momentum rows (free final gimbals) and the eigen-axis path rows.
void TimeOptimalProblem::add_end_and_path_jacobian(const double* x, SparseAccumulator& a) const {
  int row = 16 * n_;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) a.add(row + j, quat(n_) + i, L_final_(j, i));
  row += 3;
  if (s_.final_gimbals == FinalGimbals::kFree && s_.final_on_pair_family) {
    for (int j = 0; j < 2; ++j) a.add(row + j, theta(n_) + j, 1.0), a.add(row + j, theta(n_) + j + 2, 1.0);
    row += 2;
  } else if (s_.final_gimbals == FinalGimbals::kFree) {
    const Matrix34d A = cmg_jacobian(s_.spacecraft, Eigen::Map<const Vector4d>(x + theta(n_)));
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) a.add(row + j, theta(n_) + i, A(j, i));
    row += 3;
  }
  if (s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n_; ++k) {
      const Matrix34d A = cmg_jacobian(s_.spacecraft, Eigen::Map<const Vector4d>(x + theta(k)));
      for (int i = 0; i < 4; ++i) {
        a.add(row, theta(k) + i, e1_.dot(A.col(i)));
        a.add(row + 1, theta(k) + i, e2_.dot(A.col(i)));
      }
      row += 2;
    }
  }
}

void TimeOptimalProblem::hessian(const double* x, double sigma, const double* lambda, SparseAccumulator& a) const {
  const double T = x[T_index()], h = T / n_, inv_n = 1.0 / n_;
  if (!s_.rate_reference.empty()) add_objective_hessian(x, sigma, a);
  for (int k = 0; k < n_; ++k) {
    add_gimbal_defect_hessian(x, lambda, k, h, inv_n, a);
    for (int p = 0; p < 3; ++p) add_collocation_hessian(x, lambda, k, p, h, inv_n, a);
  }
  add_end_and_path_hessian(x, lambda, a);
}

// σ ∇² of the rate-tracking objective (the weights are ∝ T).
void TimeOptimalProblem::add_objective_hessian(const double* x, double sigma, SparseAccumulator& a) const {
  const double T = x[T_index()];
  std::vector<double> w;
  weights(T, w);
  for (int k = 0; k <= n_; ++k) {
    for (int i = 0; i < 4; ++i) {
      const double d = x[rate(k) + i] - s_.rate_reference[k][i];
      add_lower(a, rate(k) + i, rate(k) + i, sigma * 2.0 * w[k]);
      add_lower(a, T_index(), rate(k) + i, sigma * 2.0 * (w[k] / T) * d);
    }
  }
}

// Segment k's θ, θ̇ defects weighted by their multipliers: bilinear in T and (θ̇k, uk).
void TimeOptimalProblem::add_gimbal_defect_hessian(const double* x, const double* lambda, int k, double h, double inv_n,
                                                   SparseAccumulator& a) const {
  const Eigen::Map<const Vector4d> u(x + ctl(k));
  const double* lam = lambda + 16 * k;
  for (int i = 0; i < 4; ++i) {
    add_lower(a, T_index(), rate(k) + i, -lam[i] * inv_n);
    add_lower(a, T_index(), ctl(k) + i, -lam[i] * h * inv_n - lam[4 + i] * inv_n);
    add_lower(a, T_index(), T_index(), -lam[i] * u[i] * inv_n * inv_n);
  }
}

// μᵀF of collocation point p of segment k, μ its share of the q_m and q defects' multipliers, by the chain rule
// through y = (θp, qp, h).
void TimeOptimalProblem::add_collocation_hessian(const double* x, const double* lambda, int k, int p, double h,
                                                 double inv_n, SparseAccumulator& a) const {
  const Eigen::Map<const Vector4d> th(x + theta(k)), rt(x + rate(k)), u(x + ctl(k));
  const double* lam = lambda + 16 * k;
  const Eigen::Map<const Eigen::Vector4d> l1(lam + 8), l2(lam + 12);
  const int qidx[3] = {quat(k), mid(k), quat(k + 1)};
  const double c = kC[p], tau = c * h;
  const Eigen::Vector4d mu = kD1[p] * l1 + kD2[p] * l2;
  const Vector4d thp = th + tau * rt + 0.5 * tau * tau * u;
  const Eigen::Map<const Eigen::Vector4d> qp(x + qidx[p]);
  const Mat99 Hy = point_hessian(s_.spacecraft, W_, thp, qp, h, mu);
  const Eigen::RowVector4d g_theta = mu.transpose() * point_term(s_.spacecraft, W_, thp, qp, h).dF.block<4, 4>(0, 0);
  // Local outer variables z = (θk 0-3, θ̇k 4-7, uk 8-11, T 12, qp 13-16); Jy maps z to y = (θp, qp, h).
  Eigen::Matrix<double, 9, 17> Jy = Eigen::Matrix<double, 9, 17>::Zero();
  for (int i = 0; i < 4; ++i) {
    Jy(i, i) = 1.0;
    Jy(i, 4 + i) = tau;
    Jy(i, 8 + i) = 0.5 * tau * tau;
    Jy(i, 12) = (c * rt[i] + c * c * h * u[i]) * inv_n;
    Jy(4 + i, 13 + i) = 1.0;
  }
  Jy(8, 12) = inv_n;
  Eigen::Matrix<double, 17, 17> Hz = Jy.transpose() * Hy * Jy;
  for (int i = 0; i < 4; ++i) {  // second derivatives of θp,i in z
    Hz(12, 4 + i) += g_theta[i] * c * inv_n;
    Hz(4 + i, 12) += g_theta[i] * c * inv_n;
    Hz(12, 8 + i) += g_theta[i] * c * c * h * inv_n;
    Hz(8 + i, 12) += g_theta[i] * c * c * h * inv_n;
    Hz(12, 12) += g_theta[i] * c * c * u[i] * inv_n * inv_n;
  }
  int gz[17];
  for (int i = 0; i < 4; ++i) {
    gz[i] = theta(k) + i;
    gz[4 + i] = rate(k) + i;
    gz[8 + i] = ctl(k) + i;
    gz[13 + i] = qidx[p] + i;
  }
  gz[12] = T_index();
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j <= i; ++j) add_lower(a, gz[i], gz[j], Hz(i, j));
}

// The final momentum rows (free final gimbals) and the eigen-axis path rows weighted by their multipliers.
void TimeOptimalProblem::add_end_and_path_hessian(const double* x, const double* lambda, SparseAccumulator& a) const {
  int row = 16 * n_ + 3;
  if (s_.final_gimbals == FinalGimbals::kFree && s_.final_on_pair_family) {
    row += 2;  // linear rows
  } else if (s_.final_gimbals == FinalGimbals::kFree) {
    const Eigen::Map<const Eigen::Vector3d> l(lambda + row);
    const Eigen::Map<const Vector4d> thN(x + theta(n_));
    for (int i = 0; i < 4; ++i)
      add_lower(a, theta(n_) + i, theta(n_) + i, l.dot(cmg_second_derivative(s_.spacecraft, thN, i)));
    row += 3;
  }
  if (s_.path == PathConstraint::kEigenaxis) {
    for (int k = 1; k < n_; ++k) {
      const Eigen::Vector3d l = lambda[row] * e1_ + lambda[row + 1] * e2_;
      const Eigen::Map<const Vector4d> thk(x + theta(k));
      for (int i = 0; i < 4; ++i)
        add_lower(a, theta(k) + i, theta(k) + i, l.dot(cmg_second_derivative(s_.spacecraft, thk, i)));
      row += 2;
    }
  }
}

}  // namespace cmgatlas
