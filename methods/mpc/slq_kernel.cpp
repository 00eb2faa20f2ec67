// The SLQ iterations of SlqMpc (methods/mpc/slq_mpc.py), compiled: rollout, analytic
// quadratisation, Riccati backward pass and line search, several robots' periods in one call.
//
// SlqMpc owns the settings, their checks, the warm start and the reference; this module runs
// only the iterations of `SlqPythonSolver.solve` (methods/mpc/slq_python_solver.py), the same
// algorithm with the same names: the model of `MobileManipulatorModel` (exact arc over one
// period, its Jacobians), the OMX closed form of `OmxKinematics`, the relaxed barrier of
// `RelaxedBarrier` on the normalised margins, the Gauss-Newton tracking Hessian, the Cholesky
// solve of the regularised Q_uu (upper triangle, LAPACK dposv's algorithm), the Armijo line search and
// the Levenberg-Marquardt schedule. tests/methods/mpc/test_slq_reference.py holds both paths to
// the recording of the Python loop. Eigen is used header-only, fixed-size.

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;

namespace {

#ifndef SLQ_KERNEL_SOURCE_SHA256
#define SLQ_KERNEL_SOURCE_SHA256 "unknown"  // setup.py passes the source's digest
#endif

constexpr int kNx = 7;   // state: x, y, theta, q1..q4
constexpr int kNu = 6;   // input: v, omega, qdot1..qdot4
// Below this |a| [rad] S(a) = sin(a)/a and S'(a) come from their Taylor series.
constexpr double kSmallAngle = 1e-4;
constexpr std::array<double, 4> kLineSearchSteps = {1.0, 0.5, 0.25, 0.1};
constexpr double kArmijo = 1e-4;
constexpr double kLambdaMin = 1e-8, kLambdaMax = 1e6;

using Vec3 = Eigen::Vector3d;
using VecX = Eigen::Matrix<double, kNx, 1>;
using VecU = Eigen::Matrix<double, kNu, 1>;
using MatXX = Eigen::Matrix<double, kNx, kNx>;
using MatUU = Eigen::Matrix<double, kNu, kNu>;
using MatUX = Eigen::Matrix<double, kNu, kNx>;
using Mat3X = Eigen::Matrix<double, 3, kNx>;
using MatU8 = Eigen::Matrix<double, kNu, kNx + 1>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The relaxed log barrier B(h) of RelaxedBarrier and its first two derivatives.
struct Barrier {
  double mu, delta, log_delta;
  double value(double h) const {
    if (h > delta) return -mu * std::log(h);
    const double ratio = (h - 2.0 * delta) / delta;
    return mu * (0.5 * (ratio * ratio - 1.0) - log_delta);
  }
  double gradient(double h) const { return h > delta ? -mu / h : mu * ((h - 2.0 * delta) / delta) / delta; }
  double hessian(double h) const { return h > delta ? mu / (h * h) : mu / (delta * delta); }
  // The box -1 <= z <= 1: B(z + 1) + B(1 - z) and its derivatives with respect to z.
  double box_value(double z) const { return value(z + 1.0) + value(1.0 - z); }
  double box_gradient(double z) const { return gradient(z + 1.0) - gradient(1.0 - z); }
  double box_hessian(double z) const { return hessian(z + 1.0) + hessian(1.0 - z); }
};

// One robot's trajectory over the horizon.
struct Trajectory {
  std::vector<VecX> xs;  // N + 1 states
  std::vector<VecU> us;  // N inputs
};

// Solve M X = B in place of B with M = U^T U, U from M's upper triangle (LAPACK's dpotf2 and
// dpotrs with uplo = 'U'); false where M is not positive definite (a pivot <= 0 or NaN).
bool cholesky_solve(MatUU& m, MatU8& b) {
  for (int j = 0; j < kNu; ++j) {
    double d = m(j, j);
    for (int k = 0; k < j; ++k) d -= m(k, j) * m(k, j);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    m(j, j) = d;
    for (int i = j + 1; i < kNu; ++i) {
      double v = m(j, i);
      for (int k = 0; k < j; ++k) v -= m(k, j) * m(k, i);
      m(j, i) = v / d;
    }
  }
  for (int c = 0; c < b.cols(); ++c) {
    for (int i = 0; i < kNu; ++i) {  // U^T y = b
      double v = b(i, c);
      for (int k = 0; k < i; ++k) v -= m(k, i) * b(k, c);
      b(i, c) = v / m(i, i);
    }
    for (int i = kNu - 1; i >= 0; --i) {  // U x = y
      double v = b(i, c);
      for (int k = i + 1; k < kNu; ++k) v -= m(i, k) * b(k, c);
      b(i, c) = v / m(i, i);
    }
  }
  return true;
}

class SlqProblem {
 public:
  SlqProblem(double dt_s, const Eigen::Matrix<double, 5, 3>& offsets, const Vec3& q_weight, const VecU& r_weight,
             const std::vector<double>& stage_weights, double barrier_mu, double barrier_delta, const VecU& u_mid,
             const VecU& u_half, const Eigen::Vector4d& q_mid, const Eigen::Vector4d& q_half, double pitch_weight,
             double convergence_tolerance)
      : dt_(dt_s), t_(offsets), q_(q_weight), r_(r_weight), w_(stage_weights),
        barrier_{barrier_mu, barrier_delta, std::log(barrier_delta)}, u_mid_(u_mid), u_half_(u_half), q_mid_(q_mid),
        q_half_(q_half), pitch_(pitch_weight), tolerance_(convergence_tolerance) {
    if (!(dt_s > 0.0) || !(barrier_mu > 0.0) || !(barrier_delta > 0.0)) {
      throw std::invalid_argument("dt_s, barrier_mu and barrier_delta must be positive");
    }
    if (w_.empty()) throw std::invalid_argument("stage_weights must hold one weight per step of the horizon (N >= 1)");
    const int n = horizon();
    k_ff_.resize(n);
    k_fb_.resize(n);
    q_u_.resize(n);
    q_uu_.resize(n);
    lx_.resize(n + 1);
    lxx_.resize(n + 1);
    lu_.resize(n);
    luu_.resize(n);
    trial_.xs.resize(n + 1);
    trial_.us.resize(n);
  }

  int horizon() const { return static_cast<int>(w_.size()); }

  // Next state from x under u over one period (MobileManipulatorModel.step).
  VecX step(const VecX& x, const VecU& u) const {
    const double v = u[0], omega = u[1], theta = x[2];
    const double a = 0.5 * omega * dt_;
    const double s = std::abs(a) < kSmallAngle ? 1.0 - a * a / 6.0 : std::sin(a) / a;
    const double chord = v * dt_ * s;
    VecX out;
    out[0] = x[0] + chord * std::cos(theta + a);
    out[1] = x[1] + chord * std::sin(theta + a);
    out[2] = theta + omega * dt_;
    for (int i = 0; i < 4; ++i) out[3 + i] = x[3 + i] + dt_ * u[2 + i];
    return out;
  }

  // World end-effector position [m] and, if asked, its state Jacobian (MobileManipulatorModel.end_effector).
  Vec3 end_effector(const VecX& x, Mat3X* jac) const {
    const Vec3 t0 = t_.row(0), t1 = t_.row(1), t2 = t_.row(2), t3 = t_.row(3), t4 = t_.row(4);
    const double c1 = std::cos(x[3]), s1 = std::sin(x[3]);
    const double phi2 = x[4], phi3 = phi2 + x[5], phi4 = phi3 + x[6];
    const double c2 = std::cos(phi2), s2 = std::sin(phi2), c3 = std::cos(phi3), s3 = std::sin(phi3);
    const double c4 = std::cos(phi4), s4 = std::sin(phi4);
    const double wx = t1[0] + (c2 * t2[0] + s2 * t2[2]) + (c3 * t3[0] + s3 * t3[2]) + (c4 * t4[0] + s4 * t4[2]);
    const double wy = t1[1] + t2[1] + t3[1] + t4[1];
    const double wz = t1[2] + (-s2 * t2[0] + c2 * t2[2]) + (-s3 * t3[0] + c3 * t3[2]) + (-s4 * t4[0] + c4 * t4[2]);
    const Vec3 p(t0[0] + (c1 * wx - s1 * wy), t0[1] + (s1 * wx + c1 * wy), t0[2] + wz);
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    const Vec3 ee(x[0] + c * p[0] - s * p[1], x[1] + s * p[0] + c * p[1], p[2]);
    if (jac == nullptr) return ee;
    Eigen::Matrix<double, 3, 4> jq;
    const double d4x = -s4 * t4[0] + c4 * t4[2], d4z = -c4 * t4[0] - s4 * t4[2];
    const double d3x = d4x + (-s3 * t3[0] + c3 * t3[2]), d3z = d4z + (-c3 * t3[0] - s3 * t3[2]);
    const double d2x = d3x + (-s2 * t2[0] + c2 * t2[2]), d2z = d3z + (-c2 * t2[0] - s2 * t2[2]);
    jq.col(0) << -s1 * wx - c1 * wy, c1 * wx - s1 * wy, 0.0;
    jq.col(1) << c1 * d2x, s1 * d2x, d2z;
    jq.col(2) << c1 * d3x, s1 * d3x, d3z;
    jq.col(3) << c1 * d4x, s1 * d4x, d4z;
    jac->setZero();
    (*jac)(0, 0) = 1.0;
    (*jac)(1, 1) = 1.0;
    (*jac)(0, 2) = -s * p[0] - c * p[1];
    (*jac)(1, 2) = c * p[0] - s * p[1];
    for (int j = 0; j < 4; ++j) {
      (*jac)(0, 3 + j) = c * jq(0, j) - s * jq(1, j);
      (*jac)(1, 3 + j) = s * jq(0, j) + c * jq(1, j);
      (*jac)(2, 3 + j) = jq(2, j);
    }
    return ee;
  }

  void rollout(const VecX& x0, Trajectory& traj) const {
    traj.xs[0] = x0;
    for (int t = 0; t < horizon(); ++t) traj.xs[t + 1] = step(traj.xs[t], traj.us[t]);
  }

  // The total cost J of a trajectory against the reference (SlqPythonSolver.cost).
  double cost(const Trajectory& traj, const std::vector<Vec3>& ref) const {
    const int n = horizon();
    double tracking = 0.0, effort = 0.0, input_barrier = 0.0, joint_barrier = 0.0, pitch = 0.0;
    for (int t = 0; t < n; ++t) {
      const VecX& x = traj.xs[t + 1];
      const Vec3 err = end_effector(x, nullptr) - ref[t];
      tracking += w_[t] * (err[0] * q_[0] * err[0] + err[1] * q_[1] * err[1] + err[2] * q_[2] * err[2]);
      const VecU& u = traj.us[t];
      for (int i = 0; i < kNu; ++i) {
        effort += u[i] * r_[i] * u[i];
        input_barrier += barrier_.box_value((u[i] - u_mid_[i]) / u_half_[i]);
      }
      for (int i = 0; i < 4; ++i) joint_barrier += barrier_.box_value((x[3 + i] - q_mid_[i]) / q_half_[i]);
      const double p = x[4] + x[5] + x[6];
      pitch += p * p;
    }
    double total = tracking + effort + input_barrier + joint_barrier;
    if (pitch_ > 0.0) total += pitch_ * pitch;
    return total;
  }

  // Gradients and Hessians of the cost along the trajectory (SlqPythonSolver.quadratise).
  void quadratise(const Trajectory& traj, const std::vector<Vec3>& ref) {
    const int n = horizon();
    lx_[0].setZero();
    lxx_[0].setZero();
    Mat3X jac;
    for (int t = 1; t <= n; ++t) {
      const VecX& x = traj.xs[t];
      const Vec3 err = end_effector(x, &jac) - ref[t - 1];
      const Vec3 wq = w_[t - 1] * q_;
      const Mat3X wjac = wq.asDiagonal() * jac;
      lx_[t] = 2.0 * (wjac.transpose() * err);
      lxx_[t] = 2.0 * (jac.transpose() * wjac);
      for (int i = 0; i < 4; ++i) {
        const double z = (x[3 + i] - q_mid_[i]) / q_half_[i];
        lx_[t][3 + i] += barrier_.box_gradient(z) / q_half_[i];
        lxx_[t](3 + i, 3 + i) += barrier_.box_hessian(z) / (q_half_[i] * q_half_[i]);
      }
      if (pitch_ > 0.0) {
        const double p = x[4] + x[5] + x[6];
        lx_[t].tail<3>().array() += 2.0 * pitch_ * p;
        lxx_[t].bottomRightCorner<3, 3>().array() += 2.0 * pitch_;
      }
    }
    for (int t = 0; t < n; ++t) {
      for (int i = 0; i < kNu; ++i) {
        const double z = (traj.us[t][i] - u_mid_[i]) / u_half_[i];
        lu_[t][i] = 2.0 * r_[i] * traj.us[t][i] + barrier_.box_gradient(z) / u_half_[i];
        luu_[t][i] = 2.0 * r_[i] + barrier_.box_hessian(z) / (u_half_[i] * u_half_[i]);
      }
    }
  }

  // The Jacobians of step at (x, u) (MobileManipulatorModel.linearise): A = I + a e_theta^T with
  // a = (a0, a1, 0, ...); B's base columns (b00, b10) and (b01, b11, dt), its joint columns dt e_q.
  struct Jacobians {
    double a0, a1, b00, b10, b01, b11;
  };
  Jacobians linearise(const VecX& x, const VecU& u) const {
    const double v = u[0], omega = u[1];
    const double a = 0.5 * omega * dt_;
    double s, ds;
    if (std::abs(a) < kSmallAngle) {
      s = 1.0 - a * a / 6.0;
      ds = -a / 3.0 + a * a * a / 30.0;
    } else {
      s = std::sin(a) / a;
      ds = (a * std::cos(a) - std::sin(a)) / (a * a);
    }
    const double phi = x[2] + a, c = std::cos(phi), sn = std::sin(phi);
    const double chord = v * dt_ * s, half = 0.5 * dt_;
    return {-chord * sn, chord * c, dt_ * s * c, dt_ * s * sn, v * dt_ * half * (ds * c - s * sn),
            v * dt_ * half * (ds * sn + s * c)};
  }

  // Riccati recursion: gains and the expected-change terms; false where Q_uu + lambda I is not
  // positive definite or a gain is not finite (SlqPythonSolver.backward).
  bool backward(const Trajectory& traj, double lambda, double& dv1, double& dv2) {
    const int n = horizon();
    VecX vx = lx_[n];
    MatXX vxx = lxx_[n];
    bool finite = true;
    for (int t = n - 1; t >= 0; --t) {
      // Q_zz = l_zz + F^T V_xx F and Q_z = l_z + F^T V_x, F = [A B] applied by its sparsity
      // (the Python multiplies the dense 13 x 7 F: the same terms, summed in another order)
      const Jacobians f = linearise(traj.xs[t], traj.us[t]);
      const double dt = dt_;
      MatXX p = vxx;  // V A
      p.col(2) += f.a0 * vxx.col(0) + f.a1 * vxx.col(1);
      MatXX qxx = p;  // A^T V A + l_xx
      qxx.row(2) += f.a0 * p.row(0) + f.a1 * p.row(1);
      qxx += lxx_[t];
      MatUX qux;  // B^T V A
      qux.row(0) = f.b00 * p.row(0) + f.b10 * p.row(1);
      qux.row(1) = f.b01 * p.row(0) + f.b11 * p.row(1) + dt * p.row(2);
      qux.bottomRows<4>() = dt * p.bottomRows<4>();
      Eigen::Matrix<double, kNx, kNu> vb;  // V B
      vb.col(0) = f.b00 * vxx.col(0) + f.b10 * vxx.col(1);
      vb.col(1) = f.b01 * vxx.col(0) + f.b11 * vxx.col(1) + dt * vxx.col(2);
      vb.rightCols<4>() = dt * vxx.rightCols<4>();
      MatUU quu;  // B^T V B + l_uu
      quu.row(0) = f.b00 * vb.row(0) + f.b10 * vb.row(1);
      quu.row(1) = f.b01 * vb.row(0) + f.b11 * vb.row(1) + dt * vb.row(2);
      quu.bottomRows<4>() = dt * vb.bottomRows<4>();
      quu.diagonal() += luu_[t];
      VecX qx = vx + lx_[t];
      qx[2] += f.a0 * vx[0] + f.a1 * vx[1];
      VecU qu;
      qu[0] = f.b00 * vx[0] + f.b10 * vx[1];
      qu[1] = f.b01 * vx[0] + f.b11 * vx[1] + dt * vx[2];
      qu.tail<4>() = dt * vx.tail<4>();
      qu += lu_[t];
      MatUU reg = quu;
      reg.diagonal().array() += lambda;
      MatU8 sol;
      sol.leftCols<kNx>() = qux;
      sol.col(kNx) = qu;
      if (!cholesky_solve(reg, sol)) return false;
      k_fb_[t] = -sol.leftCols<kNx>();
      k_ff_[t] = -sol.col(kNx);
      q_u_[t] = qu;
      q_uu_[t] = quu;
      vx = qx + qux.transpose() * k_ff_[t];
      vxx = qxx + qux.transpose().lazyProduct(k_fb_[t]);
      vxx = (0.5 * (vxx + vxx.transpose())).eval();
      finite = finite && k_ff_[t].allFinite() && k_fb_[t].allFinite();
    }
    if (!finite) return false;
    dv1 = 0.0;
    dv2 = 0.0;
    for (int t = 0; t < n; ++t) {
      dv1 += k_ff_[t].dot(q_u_[t]);
      dv2 += k_ff_[t].dot(q_uu_[t] * k_ff_[t]);
    }
    dv2 *= 0.5;
    return true;
  }

  // Closed-loop rollouts with shrinking steps; the first with Armijo decrease replaces traj.
  bool line_search(const VecX& x0, Trajectory& traj, double dv1, double dv2, const std::vector<Vec3>& ref,
                   double& cost_now) {
    const int n = horizon();
    for (const double alpha : kLineSearchSteps) {
      trial_.xs[0] = x0;
      for (int t = 0; t < n; ++t) {
        trial_.us[t] = traj.us[t] + alpha * k_ff_[t] + k_fb_[t] * (trial_.xs[t] - traj.xs[t]);
        trial_.xs[t + 1] = step(trial_.xs[t], trial_.us[t]);
      }
      const double new_cost = cost(trial_, ref);
      const double expected = -(alpha * dv1 + alpha * alpha * dv2);
      if (std::isfinite(new_cost) && cost_now - new_cost >= kArmijo * expected && new_cost < cost_now) {
        std::swap(traj, trial_);
        cost_now = new_cost;
        return true;
      }
    }
    return false;
  }

  // One period's iterations (SlqPythonSolver.solve).
  py::tuple solve(const Array& x0_in, const Array& u_init, const Array& ref_in, int iterations, double lambda,
                  bool trace) {
    const int n = horizon();
    if (x0_in.size() != kNx || u_init.size() != n * kNu || ref_in.size() != n * 3) {
      throw std::invalid_argument("x0, u_init, ref must hold 7, N*6 and N*3 values for N = " + std::to_string(n));
    }
    const VecX x0 = Eigen::Map<const VecX>(x0_in.data());
    std::vector<Vec3> ref(n);
    Trajectory traj;
    traj.xs.resize(n + 1);
    traj.us.resize(n);
    for (int t = 0; t < n; ++t) {
      ref[t] = Eigen::Map<const Vec3>(ref_in.data() + 3 * t);
      traj.us[t] = Eigen::Map<const VecU>(u_init.data() + kNu * t);
    }
    rollout(x0, traj);
    double cost_now = cost(traj, ref);
    int accepted = 0, done = 0;
    std::vector<Trajectory> iterates;
    std::vector<double> iterate_costs;
    for (int i = 0; i < iterations; ++i) {
      ++done;
      if (trace) {
        iterates.push_back(traj);
        iterate_costs.push_back(cost_now);
      }
      quadratise(traj, ref);
      double dv1 = 0.0, dv2 = 0.0;
      if (!backward(traj, lambda, dv1, dv2)) {
        lambda = std::min(lambda * 10.0, kLambdaMax);
        continue;
      }
      if (-dv1 <= std::max(tolerance_ * std::abs(cost_now), 1e-12)) break;
      if (!line_search(x0, traj, dv1, dv2, ref, cost_now)) {
        lambda = std::min(lambda * 10.0, kLambdaMax);
        continue;
      }
      ++accepted;
      lambda = std::max(lambda / 10.0, kLambdaMin);
    }
    py::object traced = py::none();
    if (trace) {
      iterates.push_back(traj);
      iterate_costs.push_back(cost_now);
      const auto m = static_cast<py::ssize_t>(iterates.size());
      Array txs({m, static_cast<py::ssize_t>(n + 1), static_cast<py::ssize_t>(kNx)});
      Array tus({m, static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(kNu)});
      Array tcost(m);
      for (py::ssize_t k = 0; k < m; ++k) {
        copy_out(iterates[k], txs.mutable_data(k), tus.mutable_data(k));
        tcost.mutable_data()[k] = iterate_costs[k];
      }
      traced = py::make_tuple(txs, tus, tcost);
    }
    Array xs({static_cast<py::ssize_t>(n + 1), static_cast<py::ssize_t>(kNx)});
    Array us({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(kNu)});
    copy_out(traj, xs.mutable_data(), us.mutable_data());
    return py::make_tuple(xs, us, cost_now, lambda, done, accepted, traced);
  }

 private:
  void copy_out(const Trajectory& traj, double* xs, double* us) const {
    for (std::size_t t = 0; t < traj.xs.size(); ++t) Eigen::Map<VecX>(xs + kNx * t) = traj.xs[t];
    for (std::size_t t = 0; t < traj.us.size(); ++t) Eigen::Map<VecU>(us + kNu * t) = traj.us[t];
  }

  double dt_;
  Eigen::Matrix<double, 5, 3> t_;
  Vec3 q_;
  VecU r_;
  std::vector<double> w_;
  Barrier barrier_;
  VecU u_mid_, u_half_;
  Eigen::Vector4d q_mid_, q_half_;
  double pitch_, tolerance_;
  // workspace of one solve
  std::vector<VecU> k_ff_, q_u_, lu_, luu_;
  std::vector<MatUX> k_fb_;
  std::vector<MatUU> q_uu_;
  std::vector<VecX> lx_;
  std::vector<MatXX> lxx_;
  Trajectory trial_;
};

// Several robots' periods in one call: robot i's problem from its inputs, results in order.
py::list solve_all(const std::vector<SlqProblem*>& problems, const std::vector<Array>& x0,
                   const std::vector<Array>& u_init, const std::vector<Array>& ref, const std::vector<int>& iterations,
                   const std::vector<double>& lambdas, bool trace) {
  const std::size_t r = problems.size();
  if (x0.size() != r || u_init.size() != r || ref.size() != r || iterations.size() != r || lambdas.size() != r) {
    throw std::invalid_argument("solve_all needs one x0, u_init, ref, iteration budget and lambda per problem");
  }
  py::list out;
  for (std::size_t i = 0; i < r; ++i) {
    out.append(problems[i]->solve(x0[i], u_init[i], ref[i], iterations[i], lambdas[i], trace));
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_slq_kernel, m) {
  m.doc() = "The compiled SLQ iterations of methods.mpc.slq_mpc.SlqMpc (rollout, quadratisation, Riccati, line "
            "search).";
  m.attr("SOURCE_SHA256") = SLQ_KERNEL_SOURCE_SHA256;
  py::class_<SlqProblem>(m, "SlqProblem")
      .def(py::init<double, const Eigen::Matrix<double, 5, 3>&, const Vec3&, const VecU&, const std::vector<double>&,
                    double, double, const VecU&, const VecU&, const Eigen::Vector4d&, const Eigen::Vector4d&, double,
                    double>(),
           py::arg("dt_s"), py::arg("offsets"), py::arg("q_weight"), py::arg("r_weight"), py::arg("stage_weights"),
           py::arg("barrier_mu"), py::arg("barrier_delta"), py::arg("u_mid"), py::arg("u_half"), py::arg("q_mid"),
           py::arg("q_half"), py::arg("pitch_weight"), py::arg("convergence_tolerance"))
      .def_property_readonly("horizon", &SlqProblem::horizon)
      .def("solve", &SlqProblem::solve, py::arg("x0"), py::arg("u_init"), py::arg("ref"), py::arg("iterations"),
           py::arg("lam"), py::arg("trace") = false,
           "One period's iterations; returns (xs, us, cost, lambda, iterations run, accepted, trace or None).");
  m.def("solve_all", &solve_all, py::arg("problems"), py::arg("x0"), py::arg("u_init"), py::arg("ref"),
        py::arg("iterations"), py::arg("lambdas"), py::arg("trace") = false,
        "Each problem's period in one call; a list of SlqProblem.solve's results, in order.");
}
