#pragma once
// Direct inertial process model (paper §V): the IMU drives the prediction of eq. 1.
//   p_dot = R v,   v_dot = f + R^T g - w x v,   R_dot = R [w]x,   b_a, b_w, b_lo random walks,
// with w = w_m - b_w and f = f_m - b_a in the body (IMU) frame and g = (0, 0, -gravity) in the
// world.
#include "legato/estimator/params.hpp"
#include "legato/estimator/state.hpp"

namespace legato {

/// Bias-corrected IMU quantities held constant over one integration step.
struct ImuStepInput {
  Vec3 angular_rate = Vec3::Zero();    // w: mean over the step
  Vec3 specific_force = Vec3::Zero();  // f: mean over the step
  double dt = 0.0;                     // true step length in seconds (from timestamps)
};

/// Integrates the nominal state over one step (rotation exact for constant w; velocity and
/// position exact for constant world-frame acceleration at the mid-step attitude).
void propagate_nominal(NominalState& x, const ImuStepInput& u, const Vec3& gravity_world);

/// Propagates the error-state covariance over the same step,
///   P <- Phi (P + Qd/2) Phi^T + Qd/2,
/// the trapezoidal discretisation of the continuous noise (second-order accurate in dt), with the
/// first-order transition Phi of the linearised error dynamics, exploiting its block sparsity.
/// `x` is the state at the start of the step. With `estimate_biases` false the bias random walks
/// are not added (the biases are held: they keep their covariance but no process noise); with
/// `drive_lo_bias` false neither is leg odometry's bias random walk (no correction observes it).
void propagate_covariance(Covariance& P, const NominalState& x, const ImuStepInput& u,
                          const Vec3& gravity_world, const ImuNoiseParams& noise,
                          bool estimate_biases, bool drive_lo_bias);

/// The same step written as a plain dense Phi P Phi^T + Q: the in-run baseline of the benchmark
/// and the reference of the block-sparse version in the tests.
void propagate_covariance_dense(Covariance& P, const NominalState& x, const ImuStepInput& u,
                                const Vec3& gravity_world, const ImuNoiseParams& noise,
                                bool estimate_biases, bool drive_lo_bias);

/// The dense transition matrix Phi of one step (for tests and the baseline).
Covariance error_transition(const NominalState& x, const ImuStepInput& u,
                            const Vec3& gravity_world);

}  // namespace legato
