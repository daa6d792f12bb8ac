#include "legato/estimator/estimator.hpp"

#include <cmath>

#include "legato/estimator/ekf_update.hpp"
#include "legato/estimator/kinematics.hpp"

namespace legato {
namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

Covariance initial_covariance(const InitParams& p) {
  Eigen::Matrix<double, kStateDim, 1> d;
  d.segment<3>(kPos).setConstant(p.sigma_position * p.sigma_position);
  d.segment<3>(kVel).setConstant(p.sigma_velocity * p.sigma_velocity);
  d.segment<3>(kAtt) << p.sigma_roll_pitch * p.sigma_roll_pitch,
      p.sigma_roll_pitch * p.sigma_roll_pitch, p.sigma_yaw * p.sigma_yaw;
  d.segment<3>(kAccBias).setConstant(p.sigma_accel_bias * p.sigma_accel_bias);
  d.segment<3>(kGyroBias).setConstant(p.sigma_gyro_bias * p.sigma_gyro_bias);
  return d.asDiagonal();
}

}  // namespace

Estimator::Estimator(const RobotModel& model, const EstimatorParams& params)
    : model_(model),
      params_(params),
      gravity_world_(0.0, 0.0, -params.gravity),
      R_base_imu_(model.R_base_imu),
      t_base_imu_(model.t_base_imu),
      q_base_imu_(Quat(model.R_base_imu).normalized()),
      base_origin_in_imu_(-(model.R_base_imu.transpose() * model.t_base_imu)),
      initializer_(params.init),
      contact_(params.contact),
      leg_odometry_(params.leg_odometry) {
  filter_.P = initial_covariance(params_.init);
}

void Estimator::start_at(const FilterState& state) {
  filter_ = state;
  status_ = EstimatorStatus::kRunning;
  have_last_imu_ = false;
  predicted_ = to_base(filter_, 0);
}

void Estimator::predict(const ImuSample& imu) {
  ++counters_.ticks;
  std::uint32_t flags = 0;
  if (!finite(imu.angular_rate) || !finite(imu.specific_force)) {
    ++counters_.imu_refused_non_finite;
    predicted_.flags |= kFlagImuRefused;
    return;
  }
  if (!have_last_imu_) {
    last_imu_ = imu;
    have_last_imu_ = true;
    if (status_ == EstimatorStatus::kInitialising) initializer_.add(imu);
    filter_.time_ns = imu.time_ns;
    predicted_ = to_base(filter_, 0);
    return;
  }
  const double dt = static_cast<double>(imu.time_ns - last_imu_.time_ns) * kNsToS;
  if (!(dt > 0.0)) {
    ++counters_.imu_refused_not_monotonic;
    predicted_.flags |= kFlagImuRefused;
    return;
  }
  if (dt > params_.max_dt_s) {
    // Too long to integrate meaningfully (a clock jump, a bus that was down): re-anchor.
    ++counters_.imu_gap_too_long;
    last_imu_ = imu;
    filter_.time_ns = imu.time_ns;
    predicted_ = to_base(filter_, kFlagImuGap);
    return;
  }
  if (dt > 1.5 * params_.nominal_dt_s) {
    ++counters_.imu_late;
    flags |= kFlagImuGap;
  }

  if (status_ == EstimatorStatus::kInitialising) {
    const int restarts_before = initializer_.restarts();
    init_window_complete_ = initializer_.add(imu);
    counters_.init_restarts +=
        static_cast<std::uint64_t>(initializer_.restarts() - restarts_before);
    last_imu_ = imu;
    filter_.time_ns = imu.time_ns;
    predicted_ = to_base(filter_, flags);
    return;
  }

  // Mean bias-corrected rates over [t_{k-1}, t_k] (trapezoid of the two samples).
  ImuStepInput u;
  u.dt = dt;
  u.angular_rate = 0.5 * (last_imu_.angular_rate + imu.angular_rate) - filter_.x.gyro_bias;
  u.specific_force = 0.5 * (last_imu_.specific_force + imu.specific_force) - filter_.x.accel_bias;
  const bool estimate_biases = params_.bias_mode == BiasMode::kEstimate;
  propagate_covariance(filter_.P, filter_.x, u, gravity_world_, params_.imu, estimate_biases);
  propagate_nominal(filter_.x, u, gravity_world_);
  filter_.time_ns = imu.time_ns;
  filter_.angular_velocity = imu.angular_rate - filter_.x.gyro_bias;
  last_imu_ = imu;

  if (last_lo_.refusal != LegOdometryRefusal::kNone) flags |= kFlagNoLegOdometry;
  if (consecutive_lo_refusals_ > 0) flags |= kFlagLegOdometryGated;
  predicted_ = to_base(filter_, flags);
}

void Estimator::observe_feet(const JointSample& joints, double dt) {
  const Mat3 R_wi = filter_.x.orientation.toRotationMatrix();
  const Vec3 g_base = R_base_imu_ * (R_wi.transpose() * gravity_world_);
  const Mat3 R_ib = R_base_imu_.transpose();
  const double qd_var =
      params_.leg_odometry.joint_velocity_noise * params_.leg_odometry.joint_velocity_noise;
  LegKinematics kin;
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const LegModel& leg = model_.legs[lu];
    const LegJointSample& js = joints.legs[lu];
    FootObservation& f = feet_[lu];
    const int n = leg.num_joints;
    const bool is_finite = js.position.head(n).allFinite() && js.velocity.head(n).allFinite() &&
                           js.torque.head(n).allFinite();
    if (!js.valid || !is_finite) {
      if (!js.valid) ++counters_.legs_stale;
      if (!is_finite) ++counters_.legs_refused_non_finite;
      f.valid = false;
      contact_.reset(l);
      impact_active_[lu] = false;
      continue;
    }
    // Raw drive readings to model joint coordinates.
    LegJointVec q = LegJointVec::Zero(), qd = LegJointVec::Zero(), tau = LegJointVec::Zero();
    for (int j = 0; j < n; ++j) {
      const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      q[j] = jm.sign * js.position[j] + jm.offset;
      qd[j] = jm.sign * js.velocity[j];
      tau[j] = jm.sign * js.torque[j];
    }
    LegJointVec tau_g;
    leg_kinematics_and_gravity_torque(leg, q, g_base, kin, tau_g);
    const Vec3 f_base = ground_reaction_force(kin.foot_jacobian, tau, tau_g, n);
    const double force_z = (R_wi * (R_ib * f_base)).z();
    f.contact = contact_.update(l, force_z, dt);
    if (f.contact.impact && !impact_active_[lu]) ++counters_.impacts;
    impact_active_[lu] = f.contact.impact;

    // Into the filter's body (IMU) frame.
    const Eigen::Matrix<double, 3, kMaxJointsPerLeg> J_i = R_ib * kin.foot_jacobian;
    f.position = R_ib * (kin.foot_position - t_base_imu_);
    f.velocity = J_i * qd;
    f.velocity_covariance = qd_var * (J_i * J_i.transpose());
    f.valid = true;
  }
}

void Estimator::update_leg_odometry(const JointSample& joints) {
  double dt = static_cast<double>(joints.time_ns - last_joint_time_ns_) * kNsToS;
  if (!(dt > 0.0) || dt > params_.max_dt_s) dt = params_.nominal_dt_s;
  last_joint_time_ns_ = joints.time_ns;
  observe_feet(joints, dt);

  const double gyro_var =
      params_.imu.gyro_noise_density * params_.imu.gyro_noise_density / params_.nominal_dt_s;
  last_lo_ = leg_odometry_.measure(feet_, model_.num_legs, filter_.angular_velocity, gyro_var,
                                   filter_.x.velocity);
  for (int l = 0; l < model_.num_legs; ++l) {
    if (last_lo_.slipped[static_cast<std::size_t>(l)]) ++counters_.feet_slip_rejected;
  }
  switch (last_lo_.refusal) {
    case LegOdometryRefusal::kTooFewStanceLegs:
      ++counters_.lo_too_few_stance_legs;
      return;
    case LegOdometryRefusal::kTooFast:
      ++counters_.lo_too_fast;
      return;
    default:
      break;
  }

  const Vec3 residual = last_lo_.velocity - filter_.x.velocity;
  const bool force = consecutive_lo_refusals_ >= params_.gating.max_consecutive_refusals;
  const UpdateReport rep = update_selected_block<3>(
      filter_.x, filter_.P, residual, last_lo_.covariance, kVel, params_.gating.chi2_3dof,
      params_.bias_mode == BiasMode::kHold, force);
  switch (rep.outcome) {
    case UpdateOutcome::kApplied:
      ++counters_.lo_updates;
      if (force) ++counters_.lo_forced;
      consecutive_lo_refusals_ = 0;
      break;
    case UpdateOutcome::kGated:
      ++counters_.lo_gated;
      ++consecutive_lo_refusals_;
      break;
    case UpdateOutcome::kNotPositiveDefinite:
      ++counters_.lo_not_positive_definite;
      break;
  }
}

void Estimator::finish_initialisation_if_ready(const JointSample& joints) {
  last_joint_time_ns_ = joints.time_ns;
  if (!init_window_complete_) return;
  const StaticInitResult& r = initializer_.result();
  filter_.x = NominalState{};
  filter_.x.orientation = r.orientation;
  filter_.x.gyro_bias = r.gyro_bias;
  filter_.P = initial_covariance(params_.init);
  filter_.angular_velocity = last_imu_.angular_rate - r.gyro_bias;

  // World frame: x, y and yaw at the base's start; z = 0 on the ground under the stance feet.
  const Mat3 R_wi = r.orientation.toRotationMatrix();
  const Mat3 R_wb = R_wi * R_base_imu_.transpose();
  Vec3 p_wi = R_wb * t_base_imu_;  // base link at the origin
  observe_feet(joints, params_.nominal_dt_s);
  double z_sum = 0.0;
  int n = 0;
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    if (!feet_[lu].valid) continue;
    z_sum += (p_wi + R_wi * feet_[lu].position).z() - model_.legs[lu].foot_radius;
    ++n;
  }
  if (n > 0) p_wi.z() -= z_sum / n;
  filter_.x.position = p_wi;
  status_ = EstimatorStatus::kRunning;
  predicted_ = to_base(filter_, 0);
}

AttachResult Estimator::attach_correction(const Correction& /*correction*/) {
  ++counters_.corrections_refused_unsupported;
  return AttachResult::kUnsupported;
}

BaseStateEstimate Estimator::to_base(const FilterState& s, std::uint32_t flags) const {
  BaseStateEstimate e;
  e.time_ns = s.time_ns;
  e.status = status_;
  e.flags = flags;
  // p_b = R_bi p_i + t_bi  =>  R_wb = R_wi R_bi^T,  p_wb = p_wi - R_wb t_bi,
  // v_b = R_bi (v_i + w_i x r_i),  r_i = -R_bi^T t_bi (base origin seen from the IMU).
  e.orientation = (s.x.orientation * q_base_imu_.conjugate()).normalized();
  e.position = s.x.position - (e.orientation * t_base_imu_);
  e.velocity = R_base_imu_ * (s.x.velocity + s.angular_velocity.cross(base_origin_in_imu_));
  e.angular_velocity = R_base_imu_ * s.angular_velocity;
  e.position_std = s.P.diagonal().segment<3>(kPos).cwiseMax(0.0).cwiseSqrt();
  e.velocity_std = s.P.diagonal().segment<3>(kVel).cwiseMax(0.0).cwiseSqrt();
  e.attitude_std = s.P.diagonal().segment<3>(kAtt).cwiseMax(0.0).cwiseSqrt();
  return e;
}

}  // namespace legato
