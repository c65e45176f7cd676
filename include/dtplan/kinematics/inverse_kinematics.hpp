#pragma once
/// \file
/// Position inverse kinematics of a `dh_chain<N>` by damped least squares
/// (Levenberg–Marquardt) over the free joints, within the joint limits.
///
/// Each iteration solves for the step of the free joints
///
///     dq = Jᵀ (J Jᵀ + μ D)⁻¹ e,   e = x_target − x(q),  J the 3 × N position Jacobian,
///
/// with D = I by default. iKin's `LMCtrl` uses D = diag(J Jᵀ) (scale-invariant per task
/// axis); dtplan offers it as `ik_damping::diagonal` but defaults to μI because a task
/// axis the chain cannot move along makes a row of J, hence its diagonal entry, vanish
/// at a singularity, exactly where damping is needed. μ adapts as in LM: a step that
/// reduces |e| is taken and μ shrinks; one that does not is rejected and μ grows.
///
/// Joint limits: a limit-aware step. Joints resting on a limit that the gradient Jᵀe
/// pushes outward are frozen for the step (their Jacobian columns dropped), and the
/// new joint vector is clamped to the limits, so no returned vector violates them.
///
/// Optional linear joint constraints (e.g. `icub_arm_constraints()`): a step that would
/// increase their violation is halved until it does not (at most 12 times), then
/// rejected, so from a feasible start every iterate stays feasible.
///
/// Optional secondary task (iKin's arm solver): keep the elbow low, i.e. descend the
/// height of frame `elbow_frame` in the null space of the position task.
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/kinematics/dh_chain.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>
#include <dtplan/kinematics/jacobian.hpp>
#include <dtplan/kinematics/joint_constraints.hpp>

#include <Eigen/Core>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string_view>

namespace dtplan {

/// The damping matrix D of the DLS step.
enum class ik_damping {
  identity,  ///< μI: robust at singularities (the default)
  diagonal,  ///< μ·diag(J Jᵀ), as iKin's LMCtrl
};

/// Why an IK solve stopped.
enum class ik_status {
  converged,        ///< |e| ≤ tolerance
  iteration_limit,  ///< the iteration limit of `stop` was reached first
  time_limit,       ///< the time limit of `stop` was reached first
  stalled,          ///< no step reduces the error any more: the closest reachable point (a local optimum)
};

[[nodiscard]] constexpr std::string_view to_string(ik_status s) noexcept {
  switch (s) {
    case ik_status::converged: return "converged";
    case ik_status::iteration_limit: return "iteration_limit";
    case ik_status::time_limit: return "time_limit";
    case ik_status::stalled: return "stalled";
  }
  return "unknown";
}

/// Options of `inverse_kinematics`.
struct ik_options {
  real tolerance = 1e-5;                     ///< position error (m) at which the solve has converged
  stop_criteria stop = iteration_limit{300};  ///< iterations and time, per attempt
  ik_damping damping = ik_damping::identity;
  real mu = 1e-4;           ///< initial damping (m² for identity damping)
  real mu_min = 1e-10;
  real mu_max = 1e4;        ///< beyond this a rejected step means "stalled"
  real mu_increase = 10.0;
  real mu_decrease = 0.3;
  real max_step = 0.35;     ///< largest change of one joint per iteration (rad): keeps steps in the linear range
  real elbow_weight = 0.0;  ///< gain of the keep-the-elbow-low task (0: off); 0.05 is gentle
  std::size_t elbow_frame = 7;  ///< frame whose height the secondary task lowers (iCub arm: after the elbow link)
  std::size_t restarts = 0;     ///< extra attempts from random in-limit joint vectors when an attempt fails
  std::uint64_t seed = 1;       ///< seeds those random starts (deterministic)
  const linear_joint_constraints* constraints = nullptr;  ///< not owned; must outlive the call
};

/// The result of `inverse_kinematics`: the best joint vector found and where it puts the end effector.
template <std::size_t N>
struct ik_result {
  typename dh_chain<N>::joint_vector q;  ///< within the limits; blocked joints at their blocked values
  Eigen::Vector3d position;              ///< FK(q): the reached point (the closest found when not converged)
  real error = std::numeric_limits<real>::infinity();  ///< |target − position| (m)
  std::size_t iterations = 0;            ///< over all attempts
  std::size_t attempts = 0;
  ik_status status = ik_status::stalled;
  [[nodiscard]] bool converged() const noexcept { return status == ik_status::converged; }
};

namespace detail {

template <std::size_t N>
ik_result<N> ik_attempt(const dh_chain<N>& chain, const Eigen::Vector3d& target, typename dh_chain<N>::joint_vector q,
                        const ik_options& o, const stopwatch& clock) {
  using jv = typename dh_chain<N>::joint_vector;
  constexpr int n = static_cast<int>(N);
  q = chain.clamp(q);
  auto frames = forward_kinematics(chain, q);
  Eigen::Vector3d e = target - frames.end_effector.translation();
  real err = e.norm();
  real mu = o.mu;
  ik_result<N> r;
  r.attempts = 1;
  const real lim_eps = 1e-12;
  for (;;) {
    if (err <= o.tolerance) {
      r.status = ik_status::converged;
      break;
    }
    if (auto s = o.stop.reached(r.iterations, clock.seconds())) {
      r.status = *s == solver_status::time_limit ? ik_status::time_limit : ik_status::iteration_limit;
      break;
    }
    ++r.iterations;
    Eigen::Matrix<real, 3, n> jp = geometric_jacobian(frames, N).template topRows<3>();
    const jv g = jp.transpose() * e;
    for (int i = 0; i < n; ++i) {
      const auto& l = chain.links()[static_cast<std::size_t>(i)];
      const bool frozen = chain.is_blocked(static_cast<std::size_t>(i)) ||
                          (q[i] <= l.min + lim_eps && g[i] < 0) || (q[i] >= l.max - lim_eps && g[i] > 0);
      if (frozen) jp.col(i).setZero();
    }
    const Eigen::Matrix3d jjt = jp * jp.transpose();
    Eigen::Matrix3d damp = Eigen::Matrix3d::Identity();
    if (o.damping == ik_damping::diagonal)
      for (int k = 0; k < 3; ++k) damp(k, k) = std::max(jjt(k, k), 1e-12);
    bool accepted = false;
    while (!accepted) {
      const Eigen::Matrix3d a = jjt + mu * damp;
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(a);
      const Eigen::Vector3d y = ldlt.solve(e);
      jv dq = jp.transpose() * y;
      if (o.elbow_weight > 0.0 && o.elbow_frame <= N) {
        // Null-space descent of the elbow height: (I − J⁺J)(−w ∇z), with the damped J⁺.
        Eigen::Matrix<real, 1, n> gz = geometric_jacobian(frames, o.elbow_frame).row(2);
        for (int i = 0; i < n; ++i)
          if (jp.col(i).isZero(0.0)) gz[i] = 0.0;
        const jv sec = -o.elbow_weight * gz.transpose();
        dq += sec - jp.transpose() * ldlt.solve(jp * sec);
      }
      const real big = dq.cwiseAbs().maxCoeff();
      if (big > o.max_step) dq *= o.max_step / big;
      jv q_new = chain.clamp(q + dq);
      bool constrained = false;
      if (o.constraints) {
        const real before = o.constraints->violation(q);
        int halvings = 0;
        while (o.constraints->violation(q_new) > before + 1e-15 && halvings++ < 12) {
          dq *= 0.5;
          q_new = chain.clamp(q + dq);
        }
        if (halvings > 12) {  // no admissible step along dq: a rejected step, and more damping turns dq
          q_new = q;
          constrained = true;
        }
      }
      auto frames_new = forward_kinematics(chain, q_new);
      const Eigen::Vector3d e_new = target - frames_new.end_effector.translation();
      const real err_new = e_new.norm();
      if (err_new < err) {
        accepted = true;
        q = q_new;
        frames = frames_new;
        e = e_new;
        err = err_new;
        mu = std::max(mu * o.mu_decrease, o.mu_min);
      } else {
        mu *= o.mu_increase;
        if (mu > o.mu_max || (!constrained && (q_new - q).cwiseAbs().maxCoeff() < 1e-14)) break;
      }
    }
    if (!accepted) {
      r.status = ik_status::stalled;
      break;
    }
  }
  r.q = q;
  r.position = frames.end_effector.translation();
  r.error = err;
  return r;
}

}  // namespace detail

/// Moves the end effector of `chain` to `target` (a point in the chain's root frame),
/// starting from q0 (rad; clamped to the limits first).
///
/// Returns the converged joint vector, or the best one found with `status` saying why
/// it stopped. With `restarts` > 0, a failed attempt is retried from random in-limit
/// joint vectors (seeded by `seed`) and the best attempt is returned. Never throws
/// for an unreachable target: the result is the closest point found.
/// Complexity: per iteration one Jacobian, a 3 × 3 solve and one FK per trial step.
template <std::size_t N>
[[nodiscard]] ik_result<N> inverse_kinematics(const dh_chain<N>& chain, const Eigen::Vector3d& target,
                                              const typename dh_chain<N>::joint_vector& q0, const ik_options& options = {}) {
  if (!target.allFinite())
    throw error({.message = "IK target is not finite", .expected = "finite x, y, z", .found = "NaN or infinity"});
  const stopwatch clock;
  ik_result<N> best = detail::ik_attempt(chain, target, q0, options, clock);
  std::mt19937_64 rng(options.seed);
  std::size_t iterations = best.iterations;
  for (std::size_t k = 0; k < options.restarts && !best.converged(); ++k) {
    if (clock.seconds() >= options.stop.seconds) break;
    typename dh_chain<N>::joint_vector q;
    for (std::size_t i = 0; i < N; ++i) {
      const auto& l = chain.links()[i];
      q[static_cast<int>(i)] = std::uniform_real_distribution<real>(l.min, l.max)(rng);
    }
    auto r = detail::ik_attempt(chain, target, q, options, clock);
    iterations += r.iterations;
    if (r.error < best.error) {
      r.attempts = best.attempts + 1;
      best = r;
    } else {
      ++best.attempts;
    }
  }
  best.iterations = iterations;
  return best;
}

}  // namespace dtplan
