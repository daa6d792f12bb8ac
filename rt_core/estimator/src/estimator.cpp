#include "legato/estimator/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "legato/estimator/correction_models.hpp"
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
  d.segment<3>(kLoBias).setZero();  // b_lo starts at 0, known (state.hpp)
  return d.asDiagonal();
}

std::int64_t history_capacity(const EstimatorParams& p) {
  return static_cast<std::int64_t>(std::ceil(p.history_span_s / p.nominal_dt_s)) + 1;
}

double seconds_between(TimeNs a, TimeNs b) { return static_cast<double>(b - a) * kNsToS; }

/// b - a in seconds, or NaN when the difference overflows (absurd timestamps are refused).
double checked_seconds_between(TimeNs a, TimeNs b) {
  TimeNs d = 0;
  if (__builtin_sub_overflow(b, a, &d)) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(d) * kNsToS;
}

}  // namespace

Estimator::Estimator(const RobotModel& model, const EstimatorParams& params)
    : model_(model),
      params_(params),
      gravity_world_(0.0, 0.0, -params.gravity),
      t_base_imu_(model.t_base_imu),
      initializer_(params.init),
      contact_(params.contact),
      joint_rates_(params.leg_odometry.joint_velocity_filter_s),
      leg_odometry_(params.leg_odometry),
      history_(history_capacity(params)),
      pool_(params.corrections.max_in_flight),
      recent_ids_(4 * params.corrections.max_in_flight) {
  max_lo_refusals_ = static_cast<std::int32_t>(
      std::clamp(std::round(params.gating.max_refused_s / params.nominal_dt_s), 1.0, 1e9));
  filter_.P = initial_covariance(params_.init);
  set_mounting(model.R_base_imu);
}

void Estimator::set_mounting(const Mat3& R_base_imu) {
  R_base_imu_ = R_base_imu;
  q_base_imu_ = Quat(R_base_imu).normalized();
  base_origin_in_imu_ = -(R_base_imu.transpose() * t_base_imu_);
  imu_axes_are_base_axes_ = R_base_imu == Mat3::Identity();
}

void Estimator::start_at(const FilterState& state) {
  filter_ = state;
  status_ = EstimatorStatus::kRunning;
  have_last_imu_ = false;
  gyro_bias_reference_ = state.x.gyro_bias;
  head_step_kind_ = StepKind::kAnchor;
  for (std::int64_t seq = history_.oldest(); !history_.empty() && seq <= history_.head(); ++seq) {
    if (history_.at(seq).first_correction >= 0)
      pool_.release_chain(history_.at(seq).first_correction);
  }
  history_.clear();
  recent_ids_.clear();
  consecutive_aicp_gated_ = 0;
  refiltering_ = false;
  predicted_ = to_base(filter_, 0);
}

// ---------------------------------------------------------------------------------------------
// The steps of one history entry (shared by the live tick and re-filtering).

void Estimator::integrate(FilterState& s, const Vec3& gyro0, const Vec3& accel0, const Vec3& gyro1,
                          const Vec3& accel1, double dt) const {
  // Mean bias-corrected rates over [t_{k-1}, t_k] (trapezoid of the two samples).
  ImuStepInput u;
  u.dt = dt;
  u.angular_rate = 0.5 * (gyro0 + gyro1) - s.x.gyro_bias;
  u.specific_force = 0.5 * (accel0 + accel1) - s.x.accel_bias;
  const bool estimate_biases = params_.bias_mode == BiasMode::kEstimate;
  const bool drive_lo_bias =
      s.last_correction_ns != FilterState::kNoCorrection &&
      seconds_between(s.last_correction_ns, s.time_ns) <= params_.imu.lo_bias_window_s;
  propagate_covariance(s.P, s.x, u, gravity_world_, params_.imu, estimate_biases, drive_lo_bias);
  propagate_nominal(s.x, u, gravity_world_);
  s.angular_velocity = gyro1 - s.x.gyro_bias;
}

UpdateOutcome Estimator::apply_leg_odometry(FilterState& s, const HistoryEntry& in,
                                            std::int32_t& consecutive, bool count) {
  if (!in.lo_valid) return UpdateOutcome::kApplied;
  const Mat3 R = from_upper_triangle(in.lo_cov);
  // The measurement was formed with the gyro less the start-up bias; with the state's bias the
  // term w x x_f changes by (b_hat - b_ref) x mean foot position.
  const Vec3 v_meas =
      in.lo_velocity + (s.x.gyro_bias - gyro_bias_reference_).cross(in.lo_mean_foot);
  const bool force = consecutive >= max_lo_refusals_;
  // A body velocity says nothing about yaw: the world vertical, seen from the body, is the axis
  // the update must not rotate about.
  const Vec3 vertical_in_body = s.x.orientation.conjugate() * Vec3::UnitZ();
  // h(x) = v + R^T b_lo: leg odometry measures the base velocity plus its own slow bias (world
  // frame). H = [0, I, [R^T b_lo]x, 0, 0, R^T] (R = R_hat Exp(dtheta)).
  const Mat3 R_wi = s.x.orientation.toRotationMatrix();
  const Vec3 bias_in_body = R_wi.transpose() * s.x.lo_bias;
  const std::array<JacobianBlock, 3> H = {JacobianBlock{kVel, Mat3::Identity()},
                                          JacobianBlock{kAtt, skew(bias_in_body)},
                                          JacobianBlock{kLoBias, R_wi.transpose()}};
  const UpdateReport rep = update_block_jacobian<3>(
      s.x, s.P, Vec3(v_meas - s.x.velocity - bias_in_body), H, R, params_.gating.chi2_3dof,
      params_.bias_mode == BiasMode::kHold, force, &vertical_in_body);
  switch (rep.outcome) {
    case UpdateOutcome::kApplied:
      if (count) ++counters_.lo_updates;
      if (count && force) ++counters_.lo_forced;
      consecutive = 0;
      break;
    case UpdateOutcome::kGated:
      if (count) ++counters_.lo_gated;
      ++consecutive;
      break;
    case UpdateOutcome::kNotPositiveDefinite:
      if (count) ++counters_.lo_not_positive_definite;
      break;
  }
  s.angular_velocity = in.gyro - s.x.gyro_bias;
  return rep.outcome;
}

void Estimator::apply_corrections(std::int64_t seq, FilterState& s) {
  const ImuMounting mount{R_base_imu_, t_base_imu_};
  for (std::int16_t i = history_.at(seq).first_correction; i >= 0; i = pool_.at(i).next) {
    StoredCorrection& sc = pool_.at(i);
    UpdateReport rep;
    const bool aicp = sc.c.source == CorrectionSource::kAicp;
    if (aicp) {
      // AICP poses that keep disagreeing with the filter, each passing the registration's own
      // success tests, mean the filter has drifted beyond its covariance (leg odometry's bias):
      // after max_consecutive_aicp_gated in a row the next is applied without the gate.
      if (!sc.evaluated)
        sc.forced = consecutive_aicp_gated_ >= params_.corrections.max_consecutive_aicp_gated;
      rep = apply_aicp(s, sc.c, mount, params_, sc.forced);
    } else {
      NominalState start;
      if (!state_at(sc.c.t_start_ns, start)) {  // its start left the ring (overrun)
        ++counters_.refilter_overruns;
        continue;
      }
      rep = apply_visual_odometry(s, sc.c, start, mount, params_);
    }
    if (rep.outcome == UpdateOutcome::kApplied) s.last_correction_ns = s.time_ns;
    if (!sc.evaluated) {
      sc.evaluated = true;
      if (rep.outcome == UpdateOutcome::kApplied) {
        ++counters_.corrections_applied;
        if (aicp) {
          if (sc.forced) ++counters_.corrections_forced;
          consecutive_aicp_gated_ = 0;
        }
      } else {
        ++counters_.corrections_gated;
        if (aicp) ++consecutive_aicp_gated_;
      }
    }
  }
  s.angular_velocity = history_.at(seq).gyro - s.x.gyro_bias;
}

bool Estimator::state_at(TimeNs t, NominalState& out) const {
  const std::int64_t b = history_.first_at_or_after(t);
  if (b < 0) return false;
  FilterState sb;
  load_posterior(history_.at(b), sb);
  if (history_.at(b).time_ns == t) {
    out = sb.x;
    return true;
  }
  if (b <= history_.oldest()) return false;
  FilterState sa;
  load_posterior(history_.at(b - 1), sa);
  const double a = seconds_between(sa.time_ns, t) / seconds_between(sa.time_ns, sb.time_ns);
  out = interpolate(sa.x, sb.x, a);
  return true;
}

// ---------------------------------------------------------------------------------------------
// The live tick.

void Estimator::predict(const ImuSample& imu) {
  ++counters_.ticks;
  std::uint32_t flags = 0;
  if (!finite(imu.angular_rate) || !finite(imu.specific_force)) {
    ++counters_.imu_refused_non_finite;
    predicted_.flags |= kFlagImuRefused;
    return;
  }
  if (!(imu.angular_rate.norm() <= params_.imu_limits.max_angular_rate) ||
      !(imu.specific_force.norm() <= params_.imu_limits.max_specific_force)) {
    ++counters_.imu_refused_out_of_range;
    predicted_.flags |= kFlagImuRefused;
    return;
  }
  if (!have_last_imu_) {
    last_imu_ = imu;
    have_last_imu_ = true;
    if (status_ == EstimatorStatus::kInitialising) initializer_.add(imu);
    filter_.time_ns = imu.time_ns;
    filter_.angular_velocity = imu.angular_rate - filter_.x.gyro_bias;
    head_step_kind_ = StepKind::kAnchor;
    predicted_ = to_base(filter_, 0);
    return;
  }
  const double dt = checked_seconds_between(last_imu_.time_ns, imu.time_ns);
  if (!(dt > 0.0)) {
    ++counters_.imu_refused_not_monotonic;
    predicted_.flags |= kFlagImuRefused;
    return;
  }
  if (dt > params_.max_dt_s) {
    // Too long to integrate meaningfully (a clock jump, a bus that was down): re-anchor.
    ++counters_.imu_gap_too_long;
    if (status_ == EstimatorStatus::kInitialising) initializer_.restart();  // window broken
    last_imu_ = imu;
    filter_.time_ns = imu.time_ns;
    filter_.angular_velocity = imu.angular_rate - filter_.x.gyro_bias;
    head_step_kind_ = StepKind::kAnchor;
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

  integrate(filter_, last_imu_.angular_rate, last_imu_.specific_force, imu.angular_rate,
            imu.specific_force, dt);
  filter_.time_ns = imu.time_ns;
  last_imu_ = imu;
  head_step_kind_ = StepKind::kIntegrated;
  ++tick_filter_steps_;

  if (last_lo_.refusal != LegOdometryRefusal::kNone) flags |= kFlagNoLegOdometry;
  if (consecutive_lo_refusals_ > 0) flags |= kFlagLegOdometryGated;
  predicted_ = to_base(filter_, flags);
}

void Estimator::observe_feet(const JointSample& joints, double dt, bool standing) {
  // Gravity and the contact force are taken in the base frame (z up when the base is level), not
  // through the estimated attitude: the leg-odometry measurement then depends on the inputs only,
  // so re-filtering reproduces it exactly. (A 15 deg tilt changes f_z by 3 %.)
  const Vec3 g_base(0.0, 0.0, -params_.gravity);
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
    const ContactForceSource source = params_.contact.force_source;
    const bool differentiated =
        params_.leg_odometry.joint_velocity_source == JointVelocitySource::kDifferentiated;
    const bool is_finite =
        js.position.head(n).allFinite() && (differentiated || js.velocity.head(n).allFinite()) &&
        (source != ContactForceSource::kJointTorques || js.torque.head(n).allFinite()) &&
        (source != ContactForceSource::kFootSensor || std::isfinite(js.foot_normal_force));
    if (!js.valid || !is_finite) {
      if (!js.valid) ++counters_.legs_stale;
      if (!is_finite) ++counters_.legs_refused_non_finite;
      f.valid = false;
      contact_.reset(l);
      joint_rates_.reset(l);
      impact_active_[lu] = false;
      continue;
    }
    LegJointVec raw_rate = js.velocity;
    if (differentiated && !joint_rates_.update(l, js.position, joints.time_ns, raw_rate)) {
      if (standing) {
        raw_rate.setZero();  // the standing window: the legs are still
      } else {
        f.valid = false;  // no rate yet: the leg's first reading
        continue;
      }
    }
    // Raw drive readings to model joint coordinates.
    LegJointVec q = LegJointVec::Zero(), qd = LegJointVec::Zero(), tau = LegJointVec::Zero();
    for (int j = 0; j < n; ++j) {
      const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      q[j] = jm.sign * js.position[j] + jm.offset;
      qd[j] = jm.sign * raw_rate[j];
      tau[j] = jm.sign * js.torque[j];
    }
    LegJointVec tau_g;
    leg_kinematics_and_gravity_torque(leg, q, g_base, kin, tau_g);
    switch (source) {
      case ContactForceSource::kJointTorques:
        f.contact =
            contact_.update(l, ground_reaction_force(kin.foot_jacobian, tau, tau_g, n).z(), dt);
        break;
      case ContactForceSource::kFootSensor:
        f.contact = contact_.update(l, js.foot_normal_force, dt);
        break;
      case ContactForceSource::kContactFlag:
        f.contact = contact_.from_flag(js.foot_contact_flag);
        break;
    }
    if (f.contact.impact && !impact_active_[lu]) ++counters_.impacts;
    impact_active_[lu] = f.contact.impact;

    // Into the filter's body (IMU) frame, at the contact point. A spherical foot rolls: with no
    // slip, the material point in contact stands still, and the foot's centre moves at
    // w_foot x (r n) with w_foot = w + joint_axes qdot and n the ground normal (taken as the
    // base's z axis: the base stays near parallel to the ground, also on ramps). Eq. 2 written
    // for the contact point c = x_f - r n, whose velocity relative to the base is
    // xdot_c = (J + [r n]x A) qdot, is exact for rolling: v = -xdot_c - w x c.
    const Vec3 rn = R_ib * Vec3(0.0, 0.0, leg.foot_radius);
    Eigen::Matrix<double, 3, kMaxJointsPerLeg> J_i;
    if (imu_axes_are_base_axes_) {  // the common mounting: skip the rotations (same bits)
      J_i.noalias() = kin.foot_jacobian + skew(rn) * kin.joint_axes;
      f.position = kin.foot_position - t_base_imu_ - rn;
    } else {
      J_i.noalias() = R_ib * kin.foot_jacobian + skew(rn) * (R_ib * kin.joint_axes);
      f.position = R_ib * (kin.foot_position - t_base_imu_) - rn;
    }
    f.velocity = J_i * qd;
    f.velocity_covariance = qd_var * (J_i * J_i.transpose());
    f.flat = leg.flat_foot;
    f.rolling = false;
    if (leg.flat_foot) {
      // The sole turns relative to the base at A qdot (A: the joint axes, base frame).
      Eigen::Matrix<double, 3, kMaxJointsPerLeg> A_i;
      if (imu_axes_are_base_axes_) {
        A_i = kin.joint_axes;
        f.sole_normal = kin.foot_rotation.col(2);
      } else {
        A_i.noalias() = R_ib * kin.joint_axes;
        f.sole_normal = R_ib * kin.foot_rotation.col(2);
      }
      f.sole_rate = A_i * qd;
      f.sole_rate_covariance = qd_var * (A_i * A_i.transpose());
    }
    f.valid = true;
  }
}

double Estimator::joint_dt(const JointSample& joints) const {
  const double dt = checked_seconds_between(last_joint_time_ns_, joints.time_ns);
  return (dt > 0.0 && dt <= params_.max_dt_s) ? dt : params_.nominal_dt_s;
}

void Estimator::update_leg_odometry(const JointSample& joints) {
  const double dt = joint_dt(joints);
  last_joint_time_ns_ = joints.time_ns;
  observe_feet(joints, dt);
  mark_rolling_soles();

  const double gyro_var =
      params_.imu.gyro_noise_density * params_.imu.gyro_noise_density / params_.nominal_dt_s;
  last_lo_ = leg_odometry_.measure(feet_, model_.num_legs,
                                   last_imu_.angular_rate - gyro_bias_reference_, gyro_var);
  for (int l = 0; l < model_.num_legs; ++l) {
    if (last_lo_.slipped[static_cast<std::size_t>(l)]) ++counters_.feet_slip_rejected;
  }
  measure_sole_rate(gyro_var);
  switch (last_lo_.refusal) {
    case LegOdometryRefusal::kTooFewStanceLegs:
      ++counters_.lo_too_few_stance_legs;
      break;
    case LegOdometryRefusal::kTooFast:
      ++counters_.lo_too_fast;
      break;
    default:
      break;
  }
}

void Estimator::mark_rolling_soles() {
  // A flat sole in contact turns with the world only while it rolls on its heel or toe (touch-
  // down, push-off): its frame's origin then moves although the foot is loaded, so it does not
  // vote in leg odometry. Its rate against the world is the gyro's plus its rate against the
  // base (w + A qdot), taken with the start-up gyro bias so that replay is exact.
  const Vec3 rate = last_imu_.angular_rate - gyro_bias_reference_;
  for (int l = 0; l < model_.num_legs; ++l) {
    FootObservation& f = feet_[static_cast<std::size_t>(l)];
    if (!f.flat || !f.valid || f.contact.probability < params_.leg_odometry.min_contact_probability)
      continue;
    f.rolling = !((rate + f.sole_rate).norm() <= params_.leg_odometry.sole_max_rate);
    if (f.rolling) ++counters_.sole_rolling;
  }
}

void Estimator::measure_sole_rate(double gyro_var) {
  // A loaded stance sole flat on the ground does not turn: w_sole = w + A qdot = 0, so the gyro
  // reads  w_meas = b_w - A qdot + n  and  w_meas + A qdot  measures the bias b_w. The flat soles
  // that leg odometry used this tick vote, weighted by their contact probability. Held biases
  // take no measurement, so none is formed.
  last_sole_.valid = false;
  if (params_.bias_mode == BiasMode::kHold) return;
  const LegOdometryParams& p = params_.leg_odometry;
  double w_sum = 0.0;
  Vec3 bias = Vec3::Zero();
  Mat3 cov = Mat3::Zero();
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const FootObservation& f = feet_[lu];
    if (!f.flat || !f.valid || f.rolling || !last_lo_.used[lu] || f.contact.impact) continue;
    const double w = f.contact.probability;
    w_sum += w;
    bias += w * (last_imu_.angular_rate + f.sole_rate);
    cov += (w * w) * f.sole_rate_covariance;
  }
  if (!(w_sum > 0.0)) return;
  last_sole_.gyro_bias = bias / w_sum;
  last_sole_.covariance =
      cov / (w_sum * w_sum) + (gyro_var + p.sole_rate_sigma * p.sole_rate_sigma) * Mat3::Identity();
  last_sole_.valid = true;
}

void Estimator::apply_sole_rate(FilterState& s, const HistoryEntry& in, bool count) {
  if (!in.sole_valid) return;  // none is formed with held biases (measure_sole_rate)
  const UpdateReport rep = update_selected_block<3>(s.x, s.P, Vec3(in.sole_bias - s.x.gyro_bias),
                                                    from_upper_triangle(in.sole_cov), kGyroBias,
                                                    params_.gating.chi2_3dof, false);
  if (count && rep.outcome == UpdateOutcome::kApplied) ++counters_.sole_updates;
  if (count && rep.outcome == UpdateOutcome::kGated) ++counters_.sole_gated;
  s.angular_velocity = in.gyro - s.x.gyro_bias;
}

void Estimator::record_head() {
  // The inputs of this tick, then the leg-odometry update, then the posterior: exactly what
  // replay_entry() recomputes.
  if (HistoryEntry* old = history_.about_to_be_overwritten(); old && old->first_correction >= 0) {
    pool_.release_chain(old->first_correction);
  }
  HistoryEntry& e = history_.push();
  e.kind = history_.head() == history_.oldest() ? StepKind::kAnchor : head_step_kind_;
  e.gyro = last_imu_.angular_rate;
  e.accel = last_imu_.specific_force;
  e.lo_valid = last_lo_.valid;
  if (last_lo_.valid) {
    e.lo_velocity = last_lo_.velocity;
    e.lo_mean_foot = last_lo_.mean_foot_position;
    e.lo_cov = upper_triangle(last_lo_.covariance);
  }
  e.sole_valid = last_sole_.valid;
  if (last_sole_.valid) {
    e.sole_bias = last_sole_.gyro_bias;
    e.sole_cov = upper_triangle(last_sole_.covariance);
  }
  apply_leg_odometry(filter_, e, consecutive_lo_refusals_, true);
  apply_sole_rate(filter_, e, true);
  store_posterior(filter_, e);
  e.consecutive_lo_refusals = consecutive_lo_refusals_;
  if (refiltering_ && cursor_ < history_.oldest() + 1) {
    ++counters_.refilter_overruns;
    cursor_ = history_.oldest() + 1;
  }
}

bool Estimator::feet_standing(const JointSample& joints) {
  observe_feet(joints, joint_dt(joints), true);
  // The base of a robot that balances moves against its feet; planted feet keep their distances
  // to one another (the base's sway turns the vectors between them, not their lengths).
  std::array<double, kMaxLegs> distance{};
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const FootObservation& f = feet_[lu];
    if (!f.valid || f.contact.probability < 0.5 || f.contact.impact) {
      have_standing_distances_ = false;
      return false;
    }
    distance[lu] = (f.position - feet_[0].position).norm();
  }
  bool moved = false;
  for (int l = 1; l < model_.num_legs && have_standing_distances_; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    moved = moved ||
            !(std::abs(distance[lu] - standing_distances_[lu]) <= params_.init.max_feet_motion_m);
  }
  if (moved || !have_standing_distances_) standing_distances_ = distance;  // a window's reference
  have_standing_distances_ = true;
  return !moved;
}

void Estimator::finish_initialisation_if_ready(const JointSample& joints) {
  if (params_.init.standing == StandingDetection::kFeet) {
    // Standing is what the feet say: a window with a tick whose feet do not stand starts again.
    const bool standing = feet_standing(joints);
    if (!standing) {
      if (feet_were_standing_) ++counters_.init_restarts;
      initializer_.restart();
      init_window_complete_ = false;
    }
    feet_were_standing_ = standing;
  }
  last_joint_time_ns_ = joints.time_ns;
  if (!init_window_complete_) return;
  const StaticInitResult& r = initializer_.result();
  filter_.x = NominalState{};
  filter_.x.orientation = r.orientation;
  filter_.x.gyro_bias = r.gyro_bias;
  filter_.P = initial_covariance(params_.init);
  // The gyro bias is the mean rate of the window: its uncertainty is that of a mean of white
  // noise, density^2 / T (capped by the configured sigma). An uncertainty far above the truth
  // would be "explained" by every leg-odometry innovation through the yaw it implies.
  const double window_var = params_.imu.gyro_noise_density * params_.imu.gyro_noise_density /
                            params_.init.stationary_duration_s;
  const double bias_var =
      std::min(window_var, params_.init.sigma_gyro_bias * params_.init.sigma_gyro_bias);
  filter_.P.block<3, 3>(kGyroBias, kGyroBias) = Mat3::Identity() * bias_var;
  filter_.angular_velocity = last_imu_.angular_rate - r.gyro_bias;
  gyro_bias_reference_ = r.gyro_bias;

  // World frame: x, y and yaw at the base's start; z = 0 on the ground under the stance feet.
  // (With StandingDetection::kFeet this tick's feet are already observed.)
  if (params_.init.standing != StandingDetection::kFeet) {
    observe_feet(joints, params_.nominal_dt_s, true);
  }
  level_mount(r.mean_specific_force);
  const Mat3 R_wi = r.orientation.toRotationMatrix();
  const Mat3 R_wb = R_wi * R_base_imu_.transpose();
  Vec3 p_wi = R_wb * t_base_imu_;  // base link at the origin
  double z_sum = 0.0;
  int n = 0;
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    if (!feet_[lu].valid) continue;
    z_sum += (p_wi + R_wi * feet_[lu].position).z();  // contact points: on the ground
    ++n;
  }
  if (n > 0) p_wi.z() -= z_sum / n;
  filter_.x.position = p_wi;
  status_ = EstimatorStatus::kRunning;
  head_step_kind_ = StepKind::kAnchor;
  predicted_ = to_base(filter_, 0);
}

void Estimator::level_mount(const Vec3& mean_specific_force) {
  // The mounting starts as configured on every initialisation; feet_ were observed through it.
  set_mounting(model_.R_base_imu);
  mount_levelling_ =
      level_mount_from_feet(feet_, model_.num_legs, mean_specific_force, params_.init);
  if (mount_levelling_.outcome != MountLevellingOutcome::kApplied) return;
  // R_imu_base(new) = E R_imu_base: the base's axes as the stance feet level them.
  const Mat3& E = mount_levelling_.correction;
  set_mounting(model_.R_base_imu * E.transpose());
  for (FootObservation& f : feet_) {  // this tick's contact points, through the new mounting
    f.position = E * f.position;
    f.velocity = E * f.velocity;
    f.velocity_covariance = E * f.velocity_covariance * E.transpose();
    f.sole_rate = E * f.sole_rate;
    f.sole_rate_covariance = E * f.sole_rate_covariance * E.transpose();
    f.sole_normal = E * f.sole_normal;
  }
}

// ---------------------------------------------------------------------------------------------
// Delayed corrections and bounded re-filtering (paper Fig. 6).

AttachResult Estimator::attach_correction(const Correction& c) {
  if (status_ != EstimatorStatus::kRunning || history_.empty()) {
    ++counters_.corrections_refused_not_running;
    return AttachResult::kNotRunning;
  }
  const bool is_vo = c.source == CorrectionSource::kVisualOdometry;
  const bool known_source = is_vo || c.source == CorrectionSource::kAicp;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(c.covariance);
  const bool symmetric =
      c.covariance.allFinite() && (c.covariance - c.covariance.transpose()).cwiseAbs().maxCoeff() <=
                                      1e-9 * c.covariance.cwiseAbs().maxCoeff();
  if (!known_source || !c.translation.allFinite() || !c.rotation.coeffs().allFinite() ||
      std::abs(c.rotation.norm() - 1.0) > 1e-6 || !symmetric || llt.info() != Eigen::Success ||
      (is_vo && !(c.t_start_ns < c.t_end_ns))) {
    ++counters_.corrections_refused_invalid;
    return AttachResult::kInvalid;
  }
  if (recent_ids_.contains(c.source, c.sequence)) {
    ++counters_.corrections_refused_duplicate;
    return AttachResult::kDuplicate;
  }
  const TimeNs head_time = history_.at(history_.head()).time_ns;
  const auto tolerance_ns = static_cast<TimeNs>(params_.corrections.future_tolerance_s * 1e9);
  TimeNs ahead = 0;
  if (__builtin_sub_overflow(c.t_end_ns, head_time, &ahead) || ahead > tolerance_ns ||
      (is_vo && c.t_start_ns > head_time)) {
    ++counters_.corrections_refused_in_future;
    return AttachResult::kInFuture;
  }
  // Stamped up to the tolerance after the newest tick (clock offset): attached to the newest
  // tick and moved back to it with the state's motion by the measurement model.
  std::int64_t seq = history_.first_at_or_after(c.t_end_ns);
  if (seq < 0) seq = history_.head();
  // The entry must keep a predecessor, and a VO its start, until the replay reaches them: the
  // next tick's push may drop the oldest entry, hence the margin of one.
  const std::int64_t first_usable = history_.oldest() + 2;
  if (seq < first_usable || (is_vo && history_.contains(first_usable) &&
                             c.t_start_ns < history_.at(first_usable - 1).time_ns)) {
    ++counters_.corrections_refused_too_old;
    return AttachResult::kTooOld;
  }
  // A VO's start must lie before the entry it is applied at (its posterior is read there).
  if (is_vo && c.t_start_ns > history_.at(seq - 1).time_ns) {
    ++counters_.corrections_refused_invalid;
    return AttachResult::kInvalid;
  }
  const std::int16_t slot = pool_.allocate();
  if (slot < 0) {
    ++counters_.corrections_refused_pool_full;
    return AttachResult::kPoolFull;
  }
  StoredCorrection& sc = pool_.at(slot);
  sc.c = c;
  // Insert sorted by (capture time, source, sequence): the order of application at one entry
  // does not depend on the order of arrival.
  auto before = [&](const Correction& a, const Correction& b) {
    if (a.t_end_ns != b.t_end_ns) return a.t_end_ns < b.t_end_ns;
    if (a.source != b.source) return a.source < b.source;
    return a.sequence < b.sequence;
  };
  std::int16_t* link = &history_.at(seq).first_correction;
  while (*link >= 0 && before(pool_.at(*link).c, c)) link = &pool_.at(*link).next;
  sc.next = *link;
  *link = slot;
  recent_ids_.insert(c.source, c.sequence);
  ++counters_.corrections_attached;

  if (!refiltering_) {
    refiltering_ = true;
    cursor_ = seq;
  } else if (seq < cursor_) {
    ++counters_.refilter_restarts;
    cursor_ = seq;
  }
  return AttachResult::kAttached;
}

void Estimator::replay_entry(std::int64_t seq) {
  const HistoryEntry& prev = history_.at(seq - 1);
  HistoryEntry& e = history_.at(seq);
  FilterState s;
  load_posterior(prev, s);
  std::int32_t consecutive = prev.consecutive_lo_refusals;
  if (e.kind == StepKind::kIntegrated) {
    integrate(s, prev.gyro, prev.accel, e.gyro, e.accel, seconds_between(prev.time_ns, e.time_ns));
  } else {
    s.angular_velocity = e.gyro - s.x.gyro_bias;
  }
  s.time_ns = e.time_ns;
  apply_leg_odometry(s, e, consecutive, false);
  apply_sole_rate(s, e, false);
  apply_corrections(seq, s);
  store_posterior(s, e);
  e.consecutive_lo_refusals = consecutive;
}

void Estimator::refilter(int budget) {
  if (!refiltering_) return;
  int steps = 0;
  while (cursor_ <= history_.head() && steps < budget) {
    replay_entry(cursor_++);
    ++steps;
  }
  tick_filter_steps_ += steps;
  if (cursor_ > history_.head()) {
    // Caught up: the head adopts the re-filtered state (the green trajectory is overwritten).
    const HistoryEntry& head = history_.at(history_.head());
    load_posterior(head, filter_);
    consecutive_lo_refusals_ = head.consecutive_lo_refusals;
    refiltering_ = false;
  }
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
