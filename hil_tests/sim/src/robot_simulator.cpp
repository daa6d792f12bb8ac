#include "legato/sim/robot_simulator.hpp"

#include <algorithm>
#include <cmath>

#include "legato/estimator/kinematics.hpp"
#include "legato/sim/leg_ik.hpp"

namespace legato::sim {

namespace {

/// The trunk's vibration after a touchdown as a bump g(s) = s^3 e^(-s/tau) sin(w s): it starts at
/// rest with zero jerk and ends (cut at 25 tau, e^-25) at rest in place (g = g' = g'' = 0), so the
/// IMU's vibration integrates to zero velocity and displacement and zero attitude. Displacement
/// bump
/// -> accelerometer g''; angle bump -> gyro g' (and the accelerometer sees gravity tilted by g).
struct Bump {
  double g, d1, d2;  // g, g', g''
};
Bump bump(double s, double tau, double w) {
  const double e = std::exp(-s / tau), sn = std::sin(w * s), cs = std::cos(w * s);
  const double u = s * s * s * e;
  const double u1 = (3.0 * s * s - s * s * s / tau) * e;
  const double u2 = (6.0 * s - 6.0 * s * s / tau + s * s * s / (tau * tau)) * e;
  return {u * sn, u1 * sn + u * w * cs, u2 * sn + 2.0 * u1 * w * cs - u * w * w * sn};
}

}  // namespace

TrotGait RobotSimulator::make_gait(const RobotModel& model,
                                   const std::array<LegJointVec, kMaxLegs>& nominal_q,
                                   const BaseMotion& motion, const GaitSpec& gait) {
  std::array<Vec3, kMaxLegs> feet{};
  LegKinematics k;
  for (int l = 0; l < model.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    leg_forward_kinematics(model.legs[lu], nominal_q[lu], k);
    feet[lu] = k.foot_position;
  }
  return {motion, gait, feet, model.legs[0].foot_radius};
}

RobotSimulator::RobotSimulator(const RobotModel& model,
                               const std::array<LegJointVec, kMaxLegs>& nominal_q,
                               const SimulatorSpec& spec)
    : model_(model),
      spec_(spec),
      motion_(spec.motion),
      gait_(make_gait(model, nominal_q, motion_, spec.gait)),
      rng_(spec.seed),
      q_(nominal_q) {
  // Start standing on the ground: the base height puts the nominal feet on z = foot radius.
  // Calibration errors of this robot, from their own generator (the sensor noise sequence does
  // not depend on them).
  std::mt19937_64 err_rng(spec_.seed ^ 0x6c656761746fULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int l = 0; l < model_.num_legs; ++l) {
    LegModel& leg = model_.legs[static_cast<std::size_t>(l)];
    for (int j = 0; j < leg.num_joints; ++j) {
      encoder_offset_[static_cast<std::size_t>(l)][j] =
          spec_.errors.encoder_offset_sigma * n01(err_rng);
      JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      const double len = jm.origin_xyz.norm();
      if (j > 0 && len > 0.0)
        jm.origin_xyz *= 1.0 + spec_.errors.link_length_sigma * n01(err_rng) / len;
    }
    const double foot_len = leg.foot_xyz.norm();
    if (foot_len > 0.0)
      leg.foot_xyz *= 1.0 + spec_.errors.link_length_sigma * n01(err_rng) / foot_len;
  }
  gyro_bias_ = gaussian3(spec_.imu.gyro_turn_on_bias) + spec_.gyro_bias_offset;
  accel_bias_ = gaussian3(spec_.imu.accel_turn_on_bias) + spec_.accel_bias_offset;
  // The true IMU mounting: the config's, rotated by the alignment residual.
  const Vec3& m = spec_.errors.imu_mount_rpy;
  model_.R_base_imu = model_.R_base_imu * rpy_to_matrix(m.x(), m.y(), m.z());
  // Scale-factor errors of this IMU (from the calibration generator: the noise sequence does not
  // depend on them).
  for (int a = 0; a < 3; ++a) {
    gyro_scale_[a] = spec_.imu.gyro_scale_sigma * n01(err_rng);
    accel_scale_[a] = spec_.imu.accel_scale_sigma * n01(err_rng);
  }
  touchdown_time_.fill(-1e300);
  // Peaks of the vibration's shapes, so that the amplitudes are the largest values seen.
  const ImpactVibration& v = spec_.vibration;
  bump_peaks_ = Vec3(1.0, 1.0, 0.0);
  if (v.decay_s > 0.0) {
    const double w = 2.0 * M_PI * v.frequency_hz;
    Vec3 peaks = Vec3::Zero();
    for (int i = 0; i <= 4000; ++i) {
      const Bump b = bump(25.0 * v.decay_s * i / 4000.0, v.decay_s, w);
      peaks.x() = std::max(peaks.x(), std::abs(b.d2));
      peaks.y() = std::max(peaks.y(), std::abs(b.d1));
    }
    if (peaks.x() > 0.0 && peaks.y() > 0.0) bump_peaks_ = peaks;
  }
}

void RobotSimulator::impact_vibration(double t, Vec3& accel, Vec3& gyro, Vec3& angle) const {
  accel.setZero();
  gyro.setZero();
  angle.setZero();
  const ImpactVibration& v = spec_.vibration;
  if (v.decay_s <= 0.0 || (v.accel_amplitude == 0.0 && v.gyro_amplitude == 0.0)) return;
  const double w = 2.0 * M_PI * v.frequency_hz;
  for (int l = 0; l < model_.num_legs; ++l) {
    const double s = t - touchdown_time_[static_cast<std::size_t>(l)];
    if (s < 0.0 || s > 25.0 * v.decay_s) continue;
    const Bump b = bump(s, v.decay_s, w);
    // Front legs pitch the trunk one way, hind legs the other; left and right roll it.
    const double fore = l % 4 < 2 ? 1.0 : -1.0, left = l % 2 == 0 ? 1.0 : -1.0;
    accel += v.accel_amplitude * (b.d2 / bump_peaks_.x()) * Vec3(0.2 * fore, 0.1 * left, 1.0);
    const Vec3 axis(left, -fore, 0.0);
    gyro += v.gyro_amplitude * (b.d1 / bump_peaks_.y()) * axis;
    angle += v.gyro_amplitude * (b.g / bump_peaks_.y()) * axis;
  }
}

JointSensorNoise hyq_joint_sensors() { return {1e-4, 5e-3, 0.5, 2.0 * M_PI / 65536.0}; }

Vec3 RobotSimulator::gaussian3(double sigma) {
  if (sigma <= 0.0) return Vec3::Zero();
  const double x = normal_(rng_), y = normal_(rng_), z = normal_(rng_);
  return sigma * Vec3(x, y, z);
}

const SimSample& RobotSimulator::step() {
  const double dt = 1.0 / spec_.rate_hz;
  const double t = static_cast<double>(tick_) * dt;
  const TimeNs t_ns = spec_.start_time_ns + static_cast<TimeNs>(std::llround(t * 1e9));
  const BaseKinematics b = motion_.kinematics(t);
  const Mat3& R_wb = b.pose.rotation;
  const Vec3 g_w(0.0, 0.0, -spec_.gravity);

  // Feet: world positions from the gait (plus a slip), joint angles by IK, rates from velocities.
  GroundTruth& gt = out_.truth;
  std::array<Vec3, kMaxLegs> foot_force_w{};
  double load_sum = 0.0;
  std::array<FootState, kMaxLegs> feet{};
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    feet[lu] = gait_.foot(l, t);
    FootState& f = feet[lu];
    const LegErrors& err = spec_.errors;
    if (f.stance) {
      if (!was_stance_[lu]) {  // touchdown
        roll_offset_[lu].setZero();
        if (tick_ > 0) touchdown_time_[lu] = t;
      }
      // Slip and soft-ground sinking of this stance (decided per stance, deterministically).
      Vec3 extra = Vec3::Zero(), extra_rate = Vec3::Zero();
      if (f.stride >= 0) {
        const auto leg_id = static_cast<std::uint64_t>(l);
        const auto stride = static_cast<std::uint64_t>(f.stride);
        const double ph = f.stance_phase, ph_rate = f.stance_phase_rate;
        if (hash_uniform(spec_.seed, leg_id, stride) < err.slip_probability) {
          const double dir = 2.0 * M_PI * hash_uniform(spec_.seed, leg_id + 100, stride);
          const double mag = err.slip_max * hash_uniform(spec_.seed, leg_id + 200, stride);
          const Vec3 d(mag * std::cos(dir), mag * std::sin(dir), 0.0);
          const double u = std::clamp(ph / 0.3, 0.0, 1.0);
          extra += d * (u * u * u * (10 - 15 * u + 6 * u * u));
          if (ph < 0.3) extra_rate += d * (30 * u * u * (1 - u) * (1 - u) * ph_rate / 0.3);
        }
        const double t_touchdown = t - ph / ph_rate;
        const auto episode =
            static_cast<std::uint64_t>(std::max(0.0, t_touchdown / err.soft_episode_s));
        double sink = err.stance_settle;
        // Exactly soft_fraction of the episodes are soft, evenly spread from a seeded phase
        // (episode e is soft when floor(e f + phase) steps up at e + 1): a run's drift does not
        // hinge on how many soft episodes the dice gave it.
        const double frac = err.soft_fraction, phase = hash_uniform(spec_.seed, 999, 0);
        const auto e = static_cast<double>(episode);
        if (frac > 0.0 && std::floor((e + 1.0) * frac + phase) > std::floor(e * frac + phase))
          sink += err.soft_sink;
        extra.z() -= sink * (ph * ph * ph * (10 - 15 * ph + 6 * ph * ph));
        extra_rate.z() -= sink * (30 * ph * ph * (1 - ph) * (1 - ph) * ph_rate);
      }
      stance_extra_[lu] = extra;
      f.position_world += roll_offset_[lu] + extra;
      f.velocity_world += extra_rate;
    } else {
      if (was_stance_[lu]) liftoff_offset_[lu] = roll_offset_[lu] + stance_extra_[lu];  // lift-off
      // Blend the stance's offsets out over the swing (min-jerk, zero rate at both ends).
      const double sg = f.swing_phase;
      const double blend = sg * sg * sg * (10 - 15 * sg + 6 * sg * sg);
      const double blend_rate = 30 * sg * sg * (1 - sg) * (1 - sg) * f.swing_phase_rate;
      f.position_world += liftoff_offset_[lu] * (1.0 - blend);
      f.velocity_world -= liftoff_offset_[lu] * blend_rate;
    }
    was_stance_[lu] = f.stance;
    const SlipSpec& s = spec_.slip;
    if (l == s.leg && f.stance && t >= s.start_s) {
      f.position_world += s.velocity_world * (std::min(t, s.end_s) - s.start_s);
      if (t <= s.end_s) f.velocity_world += s.velocity_world;
    }
    gt.stance[lu] = f.stance;
    load_sum += f.load_weight;
  }
  // Ground reaction forces carry the body: sum f = m (a - g), shared by the loaded feet.
  const Vec3 f_total =
      spec_.gravity > 0 ? Vec3(model_.total_mass * (b.acceleration_world - g_w)) : Vec3::Zero();

  JointSample& js = out_.joints;
  js.time_ns = t_ns;
  const Vec3 g_b = R_wb.transpose() * g_w;
  LegKinematics k;
  for (int l = 0; l < model_.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const LegModel& leg = model_.legs[lu];
    const Vec3 rel_w = feet[lu].position_world - b.pose.position;
    const Vec3 foot_b = R_wb.transpose() * rel_w;
    foot_force_w[lu] =
        load_sum > 0 ? Vec3(f_total * (feet[lu].load_weight / load_sum)) : Vec3::Zero();
    const double since_touchdown = t - touchdown_time_[lu];
    const ImpactVibration& imp = spec_.vibration;
    if (feet[lu].stance && since_touchdown >= 0.0 && since_touchdown < imp.impact_duration_s)
      foot_force_w[lu].z() +=
          imp.impact_force_n * std::sin(M_PI * since_touchdown / imp.impact_duration_s);
    // Compliance: the loaded leg is shorter than its rigid model, so the joints stand where the
    // rigid leg would put the foot `deflection` beyond the real foot, along the hip-foot line.
    const Vec3 hip_to_foot = (foot_b - leg.joints[0].origin_xyz).normalized();
    const double deflection = spec_.errors.compliance * foot_force_w[lu].norm();
    const double deflection_rate = tick_ > 0 ? (deflection - deflection_[lu]) * spec_.rate_hz : 0.0;
    deflection_[lu] = deflection;
    const Vec3 rigid_foot_b = foot_b + deflection * hip_to_foot;
    const Vec3 foot_vel_b = R_wb.transpose() * (feet[lu].velocity_world - b.velocity_world -
                                                b.angular_velocity_world.cross(rel_w)) +
                            deflection_rate * hip_to_foot;
    solve_leg_ik(leg, rigid_foot_b, q_[lu]);
    leg_forward_kinematics(leg, q_[lu], k);
    LegJointVec qd;
    if (spec_.rolling_feet && feet[lu].stance) {
      // Rolling without slip: the centre moves at w_foot x (r z_w), w_foot = w + R A qdot, so
      // (J + [r z_b]x A) qdot = -v_b - w_b x (x_f - r z_b)   (base frame).
      const Vec3 rz_b = R_wb.transpose() * Vec3(0.0, 0.0, leg.foot_radius);
      const LegJacobian J_eff = k.foot_jacobian + skew(rz_b) * k.joint_axes;
      const Vec3 w_b = R_wb.transpose() * b.angular_velocity_world;
      const Vec3 slip_b = R_wb.transpose() * (feet[lu].velocity_world);
      const Vec3 rhs = -(R_wb.transpose() * b.velocity_world) - w_b.cross(foot_b - rz_b) + slip_b +
                       deflection_rate * hip_to_foot;
      qd = min_norm_joint_rates(J_eff, rhs, leg.num_joints);
      const Vec3 w_foot_w = b.angular_velocity_world + R_wb * (k.joint_axes * qd);
      roll_velocity_[lu] = w_foot_w.cross(Vec3(0.0, 0.0, leg.foot_radius));
      roll_offset_[lu] += roll_velocity_[lu] / spec_.rate_hz;  // for the next tick
    } else {
      qd = joint_rates_for_foot_velocity(leg, q_[lu], foot_vel_b);
    }
    const Vec3 f_b = R_wb.transpose() * foot_force_w[lu];
    // Motors hold the leg's weight and resist the ground: tau = tau_g - J^T f; plus the leg's own
    // dynamics and actuator friction, which the estimator does not model.
    LegJointVec tau = leg_gravity_torque(leg, q_[lu], g_b) - k.foot_jacobian.transpose() * f_b;
    for (int j = 0; j < leg.num_joints; ++j) {
      const double qdd = tick_ > 0 ? (qd[j] - previous_qd_[lu][j]) * spec_.rate_hz : 0.0;
      tau[j] += spec_.errors.joint_inertia * qdd + spec_.errors.joint_viscous * qd[j] +
                spec_.errors.joint_coulomb * std::tanh(qd[j] / 0.05);
    }
    previous_qd_[lu] = qd;

    LegJointSample& s = js.legs[lu];
    s.valid = true;
    for (int j = 0; j < leg.num_joints; ++j) {
      const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      // Model angle = sign * raw + offset  =>  raw = sign * (model - offset).
      s.position[j] = jm.sign * (q_[lu][j] - jm.offset - encoder_offset_[lu][j]) +
                      spec_.joints.position_sigma * normal_(rng_);
      if (spec_.joints.position_resolution > 0.0) {
        const double step = spec_.joints.position_resolution;
        s.position[j] = step * std::round(s.position[j] / step);
      }
      s.velocity[j] = jm.sign * qd[j] + spec_.joints.velocity_sigma * normal_(rng_);
      s.torque[j] = jm.sign * tau[j] + spec_.joints.torque_sigma * normal_(rng_);
    }
  }

  // IMU at its mounting point: f = R_wi^T (a_imu - g), w = R_wi^T w_w, plus biases and noise.
  const Mat3 R_wi = R_wb * model_.R_base_imu;
  const Vec3 r_w = R_wb * model_.t_base_imu;
  const Vec3& w = b.angular_velocity_world;
  const Vec3 a_imu =
      b.acceleration_world + b.angular_acceleration_world.cross(r_w) + w.cross(w.cross(r_w));
  const double sq = std::sqrt(spec_.rate_hz);  // white noise per sample: density * sqrt(rate)
  ImuSample& imu = out_.imu;
  imu.time_ns = t_ns;
  Vec3 vib_accel, vib_gyro, vib_angle;
  impact_vibration(t, vib_accel, vib_gyro, vib_angle);
  vibration_gyro_ = vib_gyro;
  const Vec3 w_i = R_wi.transpose() * w + vib_gyro;
  // The vibrating IMU is tilted by vib_angle: Exp(angle)^T f ~ f - angle x f.
  const Vec3 f_rigid = R_wi.transpose() * (a_imu - g_w);
  const Vec3 f_i = f_rigid - vib_angle.cross(f_rigid) + vib_accel;
  imu.angular_rate = w_i + gyro_scale_.cwiseProduct(w_i) + gyro_bias_ +
                     gaussian3(spec_.imu.gyro_noise_density * sq);
  imu.specific_force = f_i + accel_scale_.cwiseProduct(f_i) + accel_bias_ +
                       gaussian3(spec_.imu.accel_noise_density * sq);
  auto quantise = [](Vec3& v, double q) {
    if (q > 0.0)
      for (int a = 0; a < 3; ++a) v[a] = q * std::round(v[a] / q);
  };
  quantise(imu.angular_rate, spec_.imu.gyro_quantum);
  quantise(imu.specific_force, spec_.imu.accel_quantum);

  gt.time_ns = t_ns;
  gt.position = b.pose.position;
  gt.orientation = Quat(R_wb).normalized();
  gt.velocity_base = R_wb.transpose() * b.velocity_world;
  gt.angular_velocity_base = R_wb.transpose() * w;
  gt.imu_position = b.pose.position + r_w;
  gt.imu_orientation = Quat(R_wi).normalized();
  gt.imu_velocity = R_wi.transpose() * (b.velocity_world + w.cross(r_w));
  gt.gyro_bias = gyro_bias_;
  gt.accel_bias = accel_bias_;

  // Biases wander for the next sample.
  if (t < spec_.gyro_bias_step_time_s && t + dt >= spec_.gyro_bias_step_time_s)
    gyro_bias_ += spec_.gyro_bias_step;
  gyro_bias_ += gaussian3(spec_.imu.gyro_bias_random_walk * std::sqrt(dt));
  accel_bias_ += gaussian3(spec_.imu.accel_bias_random_walk * std::sqrt(dt));
  ++tick_;
  return out_;
}

}  // namespace legato::sim
