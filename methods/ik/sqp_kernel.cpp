// The SQP iterations of ProxsuiteSQP (methods/ik/proxsuite_sqp.py): the arm's kinematics, ProxSuite
// box-constrained QPs, compiled so that one solve is one call from Python.
//
// ProxsuiteSQP owns the problem's checks and the judging of the answer; this module runs the
// iterations and, in solve_step, the bounds from q_prev, dt and the joint limits and the clipping
// around them (one call per solve). The algorithm is the one ProxsuiteSQP's docstring
// gives, and the quantities have the names they have there.
//
// The arm's kinematic tree (revolute joints with their placements and axes, and the
// end-effector frame) is handed over from the Python ArmModel's Pinocchio model
// (ArmModel.revolute_chain), and the kernel computes that tree's kinematics itself, the way
// Pinocchio does for revolute joints (joint placement times the rotation about the axis, the
// translational Jacobian in world-aligned axes): both agree to 1e-14
// (tests/methods/ik/test_sqp_kernel.py compares them). Pinocchio's own headers are not
// included: they took two thirds of the compile (84 of 127 s of CPU, measured with g++ 12 -O2),
// for four revolute joints.

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <proxsuite/proxqp/dense/dense.hpp>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
namespace qp = proxsuite::proxqp;

namespace {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using DynMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

#ifndef SQP_KERNEL_SOURCE_SHA256
#define SQP_KERNEL_SOURCE_SHA256 "unknown"  // setup.py passes the source's digest
#endif

// A leader iterate this close to its target needs no further step [m].
constexpr double kExactM = 1e-9;
// Largest number of step halvings in the merit line search.
constexpr int kMaxHalvings = 8;

struct Settings {
  int max_iterations;
  double load_tolerance_m;
  double pitch_tolerance_rad;
  double damping;
  double residual_damping;
  double step_tolerance_rad;
  double qp_eps_abs;
  int qp_max_iterations;
  double qp_rho;
  double qp_mu_eq;
};

// A rigid placement: rotation and translation (Pinocchio's SE3).
struct Placement {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Placement operator*(const Placement& other) const {
    return {rotation * other.rotation, translation + rotation * other.translation};
  }
};

Placement placement_of(const Mat4& homogeneous) {
  return {homogeneous.topLeftCorner<3, 3>(), homogeneous.topRightCorner<3, 1>()};
}

// Rotation by angle q about the unit axis u (Rodrigues, as Pinocchio's revolute joints compute it).
Mat3 rotation_about(const Vec3& u, double q) {
  const double c = std::cos(q), s = std::sin(q), t = 1.0 - c;
  Mat3 r;
  r << c + t * u.x() * u.x(), t * u.x() * u.y() - s * u.z(), t * u.x() * u.z() + s * u.y(),
      t * u.x() * u.y() + s * u.z(), c + t * u.y() * u.y(), t * u.y() * u.z() - s * u.x(),
      t * u.x() * u.z() - s * u.y(), t * u.y() * u.z() + s * u.x(), c + t * u.z() * u.z();
  return r;
}

class SqpKernel {
 public:
  SqpKernel(const std::vector<int>& parents, const std::vector<Mat4>& placements, const std::vector<Vec3>& axes,
            int ee_parent, const Mat4& ee_placement, const Settings& settings)
      : s_(settings) {
    if (settings.max_iterations < 1 || settings.qp_max_iterations < 1) {
      throw std::invalid_argument("max_iterations and qp_max_iterations must be >= 1");
    }
    if (parents.size() != 4 || placements.size() != 4 || axes.size() != 4) {
      throw std::invalid_argument("SqpKernel needs exactly 4 joints (parents, placements, axes)");
    }
    for (int i = 0; i < 4; ++i) {
      if (parents[i] < 0 || parents[i] > i) {
        throw std::invalid_argument("joint " + std::to_string(i + 1) + " has parent " + std::to_string(parents[i]) +
                                    ", allowed 0.." + std::to_string(i));
      }
      parents_[i] = parents[i];
      placements_[i] = placement_of(placements[i]);
      axes_[i] = axes[i].normalized();
    }
    if (ee_parent < 0 || ee_parent > 4) {
      throw std::invalid_argument("end-effector parent joint must be in 0..4, got " + std::to_string(ee_parent));
    }
    ee_parent_ = ee_parent;
    ee_placement_ = placement_of(ee_placement);
    // the joints that move the end effector: its parent joint and that joint's ancestors
    for (int j = ee_parent; j > 0; j = parents_[j - 1]) {
      supports_ee_[j - 1] = true;
    }
    a_[0] = DynMat(1, 4);
    a_[0] << 0.0, 1.0, 1.0, 1.0;
    a_[1] = DynMat::Zero(2, 4);
    a_[1].row(0) << 0.0, 1.0, 1.0, 1.0;
    b_[0] = Eigen::VectorXd::Zero(1);
    b_[1] = Eigen::VectorXd::Zero(2);
    for (int k = 0; k < 2; ++k) {
      qps_.emplace_back(new_qp(k + 1, &a_[k], &b_[k]));
    }
    restore_ = std::make_unique<qp::dense::QP<double>>(new_qp(0, nullptr, nullptr));
  }

  const Settings& settings() const { return s_; }

  // The joints' limits [rad] and speed limits [rad/s] that solve_step's bounds are built from.
  void set_limits(const Vec4& lower, const Vec4& upper, const Vec4& velocity_limit) {
    if (!lower.allFinite() || !upper.allFinite() || !velocity_limit.allFinite() || (lower.array() > upper.array()).any() ||
        (velocity_limit.array() < 0.0).any()) {
      throw std::invalid_argument("limits must be finite, lower <= upper and velocity_limit >= 0");
    }
    lower_ = lower;
    upper_ = upper;
    velocity_limit_ = velocity_limit;
    has_limits_ = true;
  }

  // One whole solve from q_prev, the wrapper's one call: the box max(lower, q_prev - v dt) ..
  // min(upper, q_prev + v dt), the start q_prev clipped into it, the iterations, and the answer
  // clipped into the box; the arithmetic of IKProblem.build / start / result operand for operand.
  // Returns (q [rad], iterations, code): code 0 solved and clipped; 1 the box is empty (q is
  // q_prev, nothing solved); 2 the iterate is not finite (q unclipped); 3 an input is not finite,
  // or dt_s (follower: length) not > 0 (q is q_prev, nothing solved). Codes 1 and 2 are for
  // IKProblem to judge, 3 for IKProblem.build to name the input.
  // (Eigen::Ref: a float64 NumPy array is read in place, where a plain Vec3 argument is copied
  // through a temporary NumPy array, about 0.2 us each.)
  std::tuple<Vec4, int, int> solve_step(const Eigen::Ref<const Vec3>& target, const Eigen::Ref<const Vec4>& q_prev,
                                        double dt_s, bool follower, const Eigen::Ref<const Vec3>& leader,
                                        double length) {
    if (!has_limits_) {
      throw std::logic_error("solve_step needs set_limits first");
    }
    if (!target.allFinite() || !q_prev.allFinite() || !(dt_s > 0.0 && std::isfinite(dt_s)) ||
        (follower && (!leader.allFinite() || !(length > 0.0 && std::isfinite(length))))) {
      return {q_prev, 0, 3};
    }
    Vec4 lo, hi, q;
    bool empty = false;
    for (int i = 0; i < 4; ++i) {
      const double reach = velocity_limit_[i] * dt_s;
      const double l = q_prev[i] - reach, h = q_prev[i] + reach;
      lo[i] = l > lower_[i] ? l : lower_[i];
      hi[i] = h < upper_[i] ? h : upper_[i];
      empty = empty || lo[i] > hi[i];
      q[i] = clip(q_prev[i], lo[i], hi[i]);
    }
    if (empty) {
      return {q_prev, 0, 1};
    }
    auto [q_out, iterations] = solve(target, q, lo, hi, follower, leader, length);
    if (!q_out.allFinite()) {
      return {q_out, iterations, 2};
    }
    for (int i = 0; i < 4; ++i) {
      q_out[i] = clip(q_out[i], lo[i], hi[i]);
    }
    return {q_out, iterations, 0};
  }

  // End-effector position [m] and translational Jacobian [m/rad] at q (base frame): joint i's
  // placement is its parent's times its own placement times the rotation about its axis; its
  // Jacobian column, for a joint that moves the end effector, is (R_i axis_i) x (p_ee - p_i).
  std::pair<Vec3, Mat34> fk_jacobian(const Vec4& q) {
    Placement joint[5];  // 0: the base (Pinocchio's universe), 1..4: the joints
    for (int i = 0; i < 4; ++i) {
      joint[i + 1] = joint[parents_[i]] * placements_[i];
      joint[i + 1].rotation = joint[i + 1].rotation * rotation_about(axes_[i], q[i]);
    }
    const Vec3 pos = (joint[ee_parent_] * ee_placement_).translation;
    Mat34 jac = Mat34::Zero();
    for (int i = 0; i < 4; ++i) {
      if (supports_ee_[i]) {
        jac.col(i) = (joint[i + 1].rotation * axes_[i]).cross(pos - joint[i + 1].translation);
      }
    }
    return {pos, jac};
  }

  // The problem's terms at one iterate: kinematics, target error, pitch and (follower) load length.
  struct Point {
    Vec3 pos = Vec3::Zero();
    Mat34 jac = Mat34::Zero();
    Vec3 err = Vec3::Zero();
    double err2 = 0.0;
    double pitch = 0.0;
    Vec3 to_leader = Vec3::Zero();
    double dist = 0.0;
    double gap = 0.0;  // ||leader - pos|| - length; 0 for the leader's problem
    bool finite() const { return std::isfinite(err2) && std::isfinite(gap); }
  };

  Point evaluate(const Vec4& q, const Vec3& target, bool follower, const Vec3& leader, double length) {
    Point p;
    std::tie(p.pos, p.jac) = fk_jacobian(q);
    p.err = p.pos - target;
    p.err2 = p.err.squaredNorm();
    p.pitch = q[1] + q[2] + q[3];
    if (follower) {
      p.to_leader = leader - p.pos;
      p.dist = p.to_leader.norm();
      p.gap = p.dist - length;
    }
    return p;
  }

  // d/dq ||leader - fk(q)|| = -(leader - fk)^T J / ||leader - fk|| (the first Jacobian row at dist 0).
  static Eigen::RowVector4d length_row(const Point& p) {
    if (p.dist > 1e-12) {
      return -(p.to_leader.transpose() * p.jac) / p.dist;
    }
    return -p.jac.row(0);
  }

  // SQP from q (already inside [lo, hi]); returns (q, iterations). A follower has leader_ee.
  std::tuple<Vec4, int> solve(const Vec3& target, Vec4 q, const Vec4& lo, const Vec4& hi, bool follower,
                              const Vec3& leader, double length) {
    const int k = follower ? 1 : 0;
    DynMat& a = a_[k];
    Eigen::VectorXd& b = b_[k];
    qp::dense::QP<double>& solver = qps_[k];
    const double pitch_ok = 0.1 * s_.pitch_tolerance_rad;
    const double length_ok = 0.1 * s_.load_tolerance_m;
    // violations below these count as zero in the merit, so QP round-off in the equalities
    // cannot outweigh a tiny objective and reject good steps
    const double pitch_floor = 0.01 * pitch_ok;
    const double length_floor = 0.01 * length_ok;

    Point cur = evaluate(q, target, follower, leader, length);
    // a problem whose terms overflow (a leader 1e30 m away) would only feed NaN to ProxSuite,
    // which then spends its whole iteration budget on it: return the start, to be judged
    if (!cur.finite()) {
      return {q, 0};
    }
    auto violation = [&](const Point& p) {
      return (std::abs(p.pitch) > pitch_floor ? std::abs(p.pitch) : 0.0) +
             (std::abs(p.gap) > length_floor ? std::abs(p.gap) : 0.0);
    };
    double mu = 1.0, last_step = 0.0;
    int iterations = 0;
    Mat4 hess;
    Vec4 grad, l_box, u_box, dq, q_new;
    while (iterations < s_.max_iterations) {
      ++iterations;
      hess.noalias() = cur.jac.transpose() * cur.jac;
      hess.diagonal().array() += s_.damping + s_.residual_damping * cur.err2;
      grad.noalias() = cur.jac.transpose() * cur.err;
      b[0] = -cur.pitch;
      l_box = lo - q;
      u_box = hi - q;
      if (follower) {
        a.row(1) = length_row(cur);
        b[1] = -cur.gap;
        solver.update(hess, grad, a, b, std::nullopt, std::nullopt, std::nullopt, l_box, u_box);
      } else {
        solver.update(hess, grad, std::nullopt, b, std::nullopt, std::nullopt, std::nullopt, l_box, u_box);
      }
      solver.solve();
      if (solver.results.info.status == qp::QPSolverOutput::PROXQP_SOLVED) {
        dq = solver.results.x;
        mu = std::max(mu, 1.5 * solver.results.y.cwiseAbs().maxCoeff() + 1e-3);
      } else {
        dq = relaxed_step(solver, a, b, l_box, u_box);
      }
      if (!dq.allFinite()) {
        break;
      }
      const double err2_old = cur.err2;
      const double violation0 = violation(cur);
      const double merit0 = 0.5 * cur.err2 + mu * violation0;
      const double slope = std::min(grad.dot(dq) - mu * violation0, 0.0);
      const double step = dq.cwiseAbs().maxCoeff();
      // a step below tolerance is taken as it is: at the solution round-off decides the merit
      // comparison and halving it would only waste evaluations
      const bool tiny = step <= s_.step_tolerance_rad;
      double alpha = 1.0;
      Point trial;
      for (int h = 0; h < (tiny ? 1 : kMaxHalvings); ++h) {
        q_new = q + alpha * dq;
        trial = evaluate(q_new, target, follower, leader, length);
        if (!trial.finite()) {
          return {q, iterations};  // the last finite iterate (no closing projection)
        }
        if (tiny || 0.5 * trial.err2 + mu * violation(trial) <= merit0 + 1e-4 * alpha * slope) {
          break;
        }
        alpha *= 0.5;
      }
      q = q_new;
      cur = trial;
      if (std::abs(cur.pitch) <= pitch_ok && std::abs(cur.gap) <= length_ok) {
        if (!follower && cur.err2 <= kExactM * kExactM) {
          break;
        }
        // distance to the solution from the contraction of full steps (linear convergence)
        const double rate = (alpha == 1.0 && last_step > 0.0) ? std::min(step / last_step, 0.9) : 0.9;
        const double remaining = alpha == 1.0 ? step * rate / (1.0 - rate) : step;
        // ... except while a leader's residual still collapses (quadratic convergence)
        if ((tiny || remaining <= s_.step_tolerance_rad) && (follower || cur.err2 > 0.25 * err2_old)) {
          break;
        }
      }
      last_step = alpha * step;
    }
    if (follower && cur.dist > 1e-12 && std::abs(cur.gap) <= length_ok && std::abs(cur.pitch) <= pitch_ok) {
      q = onto_equalities(q, cur.pitch, cur.gap, length_row(cur).transpose(), lo, hi);
    }
    return {q, iterations};
  }

 private:
  // min(max(x, lo), hi) with np.minimum(np.maximum(x, lo), hi)'s operand on finite floats.
  static double clip(double x, double lo, double hi) {
    x = lo > x ? lo : x;
    return hi < x ? hi : x;
  }

  // A closing Newton projection of the follower's iterate onto both linearised equalities.
  // The SQP stops with the load-length gap its last linearisation left, ~1e-8 m; the
  // minimum-norm step dq = A^T (A A^T)^-1 (-[pitch, gap]), A = [[0 1 1 1], g], takes it to
  // round-off at the cost of a 2x2 solve. The step is of the gap's size (~1e-8 rad), so the
  // objective moves by far less than the solvers' agreement. Skipped if it would leave the box.
  static Vec4 onto_equalities(const Vec4& q, double pitch, double gap, const Vec4& g, const Vec4& lo, const Vec4& hi) {
    const double pg = g[1] + g[2] + g[3];
    const double gg = g.squaredNorm();
    const double det = 3.0 * gg - pg * pg;
    if (det <= 1e-12 * gg) {
      return q;
    }
    const double u = (-gg * pitch + pg * gap) / det;
    const double w = (-3.0 * gap + pg * pitch) / det;
    Vec4 q_new = q + w * g;
    q_new.tail<3>().array() += u;
    if ((q_new.array() < lo.array()).any() || (q_new.array() > hi.array()).any()) {
      return q;
    }
    return q_new;
  }

  // Step for a subproblem with no solution in the box: relax the equalities first. The
  // least-violation right-hand side comes from min ||a dq - b||^2 + damping ||dq||^2 over the
  // box; the subproblem (H, g and bounds already loaded) is re-solved with that right-hand side,
  // feasible by construction. Falls back to the restoration step if ProxSuite still fails.
  Vec4 relaxed_step(qp::dense::QP<double>& solver, const DynMat& a, const Eigen::VectorXd& b, const Vec4& l_box,
                    const Vec4& u_box) {
    const Mat4 h = a.transpose() * a + s_.damping * Mat4::Identity();
    const Vec4 g = -(a.transpose() * b);
    restore_->update(h, g, std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, l_box, u_box);
    restore_->solve();
    const Vec4 dq_restore = restore_->results.x.cwiseMax(l_box).cwiseMin(u_box);
    const Eigen::VectorXd b_relaxed = a * dq_restore;
    solver.update(std::nullopt, std::nullopt, a, b_relaxed, std::nullopt, std::nullopt, std::nullopt, std::nullopt,
                  std::nullopt);
    solver.solve();
    if (solver.results.info.status == qp::QPSolverOutput::PROXQP_SOLVED) {
      return solver.results.x;
    }
    return dq_restore;
  }

  qp::dense::QP<double> new_qp(int n_eq, const DynMat* a, const Eigen::VectorXd* b) const {
    qp::dense::QP<double> solver(4, n_eq, 0, true);
    solver.settings.eps_abs = s_.qp_eps_abs;
    solver.settings.eps_rel = 0.0;
    solver.settings.max_iter = s_.qp_max_iterations;
    // the previous subproblem's solution is a poor guess for the next one (measured slower)
    solver.settings.initial_guess = qp::InitialGuessStatus::EQUALITY_CONSTRAINED_INITIAL_GUESS;
    solver.settings.verbose = false;
    solver.settings.default_rho = s_.qp_rho;
    solver.settings.default_mu_eq = s_.qp_mu_eq;
    const Mat4 eye = Mat4::Identity();
    const Vec4 zero = Vec4::Zero(), ones = Vec4::Ones(), minus_ones = -Vec4::Ones();
    if (a == nullptr) {
      solver.init(eye, zero, std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, minus_ones, ones);
    } else {
      solver.init(eye, zero, *a, *b, std::nullopt, std::nullopt, std::nullopt, minus_ones, ones);
    }
    return solver;
  }

  Settings s_;
  Vec4 lower_ = Vec4::Zero(), upper_ = Vec4::Zero(), velocity_limit_ = Vec4::Zero();
  bool has_limits_ = false;
  int parents_[4] = {0, 0, 0, 0};
  Placement placements_[4];
  Vec3 axes_[4];
  int ee_parent_ = 0;
  Placement ee_placement_;
  bool supports_ee_[4] = {false, false, false, false};
  DynMat a_[2];
  Eigen::VectorXd b_[2];
  std::vector<qp::dense::QP<double>> qps_;
  std::unique_ptr<qp::dense::QP<double>> restore_;
};

}  // namespace

PYBIND11_MODULE(_sqp_kernel, m) {
  m.doc() = "The compiled SQP loop of methods.ik.proxsuite_sqp.ProxsuiteSQP (the arm's kinematics + ProxSuite).";
  m.attr("SOURCE_SHA256") = SQP_KERNEL_SOURCE_SHA256;
  py::class_<Settings>(m, "Settings")
      .def(py::init<int, double, double, double, double, double, double, int, double, double>(),
           py::arg("max_iterations"), py::arg("load_tolerance_m"), py::arg("pitch_tolerance_rad"), py::arg("damping"),
           py::arg("residual_damping"), py::arg("step_tolerance_rad"), py::arg("qp_eps_abs"),
           py::arg("qp_max_iterations"), py::arg("qp_rho"), py::arg("qp_mu_eq"))
      .def_readonly("max_iterations", &Settings::max_iterations)
      .def_readonly("load_tolerance_m", &Settings::load_tolerance_m)
      .def_readonly("pitch_tolerance_rad", &Settings::pitch_tolerance_rad)
      .def_readonly("damping", &Settings::damping)
      .def_readonly("residual_damping", &Settings::residual_damping)
      .def_readonly("step_tolerance_rad", &Settings::step_tolerance_rad)
      .def_readonly("qp_eps_abs", &Settings::qp_eps_abs)
      .def_readonly("qp_max_iterations", &Settings::qp_max_iterations)
      .def_readonly("qp_rho", &Settings::qp_rho)
      .def_readonly("qp_mu_eq", &Settings::qp_mu_eq);
  py::class_<SqpKernel>(m, "SqpKernel")
      .def(py::init<const std::vector<int>&, const std::vector<Mat4>&, const std::vector<Vec3>&, int, const Mat4&,
                    const Settings&>(),
           py::arg("parents"), py::arg("placements"), py::arg("axes"), py::arg("ee_parent"), py::arg("ee_placement"),
           py::arg("settings"))
      .def_property_readonly("settings", &SqpKernel::settings, "The settings the kernel was built with.")
      .def("fk_jacobian", &SqpKernel::fk_jacobian, py::arg("q"),
           "End-effector position [m] and translational Jacobian [m/rad] at q, in the base frame.")
      .def("solve", &SqpKernel::solve, py::arg("target"), py::arg("q"), py::arg("lo"), py::arg("hi"),
           py::arg("follower"), py::arg("leader"), py::arg("length"),
           "SQP iterations from q inside [lo, hi]; returns (q [rad], iterations).")
      .def("set_limits", &SqpKernel::set_limits, py::arg("lower"), py::arg("upper"), py::arg("velocity_limit"),
           "Joint limits [rad] and speed limits [rad/s] for solve_step.")
      .def("solve_step", &SqpKernel::solve_step, py::arg("target"), py::arg("q_prev"), py::arg("dt_s"),
           py::arg("follower"), py::arg("leader"), py::arg("length"),
           "A whole solve from q_prev: bounds, clipped start, iterations, clipped answer; returns "
           "(q [rad], iterations, code): 0 done, 1 empty bounds (q = q_prev), 2 iterate not finite, "
           "3 an input not finite or dt (length) not > 0.");
}
