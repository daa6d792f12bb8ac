#include "estimator_section.hpp"

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "imu_presets.hpp"
#include "units.hpp"

namespace legato::config::detail {
namespace {

/// The value of an optional key that names one of `choices`, into `out` (unchanged when the key
/// is absent); another name fails with "must be 'a', 'b' or 'c' (got 'x')".
template <typename E>
void read_choice(const MapReader& m, std::string_view key,
                 std::initializer_list<std::pair<std::string_view, E>> choices, E& out) {
  const std::optional<Value> v = m.find(key);
  if (!v) return;
  const std::string name = v->string();
  std::string expected;
  std::size_t i = 0;
  for (const auto& [text, value] : choices) {
    if (name == text) {
      out = value;
      return;
    }
    expected += (i == 0 ? "'" : (i + 1 == choices.size() ? " or '" : ", '"));
    expected += text;
    expected += '\'';
    ++i;
  }
  v->fail("must be " + expected + " (got '" + name + "')");
}

void read_imu_noise(const MapReader& m, ImuNoiseParams& p) {
  p.gyro_noise_density =
      m.number_or("gyro_noise_density", p.gyro_noise_density, Bound::kNonNegative);
  p.accel_noise_density =
      m.number_or("accel_noise_density", p.accel_noise_density, Bound::kNonNegative);
  p.gyro_bias_random_walk =
      m.number_or("gyro_bias_random_walk", p.gyro_bias_random_walk, Bound::kNonNegative);
  p.accel_bias_random_walk =
      m.number_or("accel_bias_random_walk", p.accel_bias_random_walk, Bound::kNonNegative);
  p.position_random_walk =
      m.number_or("position_random_walk", p.position_random_walk, Bound::kNonNegative);
  p.lo_bias_random_walk_horizontal = m.number_or(
      "lo_bias_random_walk_horizontal", p.lo_bias_random_walk_horizontal, Bound::kNonNegative);
  p.lo_bias_random_walk_vertical = m.number_or("lo_bias_random_walk_vertical",
                                               p.lo_bias_random_walk_vertical, Bound::kNonNegative);
  p.lo_bias_window_s = m.number_or("lo_bias_window_s", p.lo_bias_window_s, Bound::kPositive);
}

void read_init(const MapReader& m, InitParams& p) {
  p.stationary_duration_s =
      m.number_or("stationary_duration_s", p.stationary_duration_s, Bound::kPositive);
  p.max_gyro_std = m.number_or("max_gyro_std", p.max_gyro_std, Bound::kPositive);
  p.max_accel_std = m.number_or("max_accel_std", p.max_accel_std, Bound::kPositive);
  read_choice<StandingDetection>(
      m, "standing", {{"imu", StandingDetection::kImu}, {"feet", StandingDetection::kFeet}},
      p.standing);
  p.max_feet_motion_m = m.number_or("max_feet_motion_m", p.max_feet_motion_m, Bound::kPositive);
  p.sigma_position = m.number_or("sigma_position", p.sigma_position, Bound::kNonNegative);
  p.sigma_velocity = m.number_or("sigma_velocity", p.sigma_velocity, Bound::kNonNegative);
  if (auto v = m.find("sigma_roll_pitch_deg")) {
    p.sigma_roll_pitch = deg_to_rad(v->number(Bound::kNonNegative));
  }
  if (auto v = m.find("sigma_yaw_deg")) p.sigma_yaw = deg_to_rad(v->number(Bound::kNonNegative));
  p.sigma_accel_bias = m.number_or("sigma_accel_bias", p.sigma_accel_bias, Bound::kNonNegative);
  p.sigma_gyro_bias = m.number_or("sigma_gyro_bias", p.sigma_gyro_bias, Bound::kNonNegative);
  p.level_mount_from_feet = m.boolean_or("level_mount_from_feet", p.level_mount_from_feet);
  if (auto v = m.find("max_mount_correction_deg")) {
    p.max_mount_correction = deg_to_rad(v->number(Bound::kPositive));
  }
  p.min_feet_spread_m = m.number_or("min_feet_spread_m", p.min_feet_spread_m, Bound::kPositive);
}

void read_contact(const MapReader& m, ContactParams& p) {
  read_choice<ContactForceSource>(m, "force_source",
                                  {{"joint_torques", ContactForceSource::kJointTorques},
                                   {"foot_sensor", ContactForceSource::kFootSensor},
                                   {"contact_flag", ContactForceSource::kContactFlag}},
                                  p.force_source);
  read_choice<ContactModel>(
      m, "model",
      {{"logistic", ContactModel::kLogistic}, {"schmitt", ContactModel::kSchmittTrigger}}, p.model);
  p.beta0 = m.number_or("beta0", p.beta0, Bound::kAny);
  // A negative slope would make a harder push less likely to be a contact.
  p.beta1 = m.number_or("beta1", p.beta1, Bound::kPositive);
  p.schmitt_low_n = m.number_or("schmitt_low_n", p.schmitt_low_n, Bound::kNonNegative);
  p.schmitt_high_n = m.number_or("schmitt_high_n", p.schmitt_high_n, Bound::kPositive);
  if (!(p.schmitt_low_n < p.schmitt_high_n)) {
    m.fail_at(m.has("schmitt_low_n") ? "schmitt_low_n" : "schmitt_high_n",
              "schmitt_low_n (" + format_number(p.schmitt_low_n) +
                  " N) must be below schmitt_high_n (" + format_number(p.schmitt_high_n) + " N)");
  }
  p.impact_force_rate = m.number_or("impact_force_rate", p.impact_force_rate, Bound::kPositive);
  p.impact_hold_s = m.number_or("impact_hold_s", p.impact_hold_s, Bound::kNonNegative);
}

void read_leg_odometry(const MapReader& m, LegOdometryParams& p, int num_legs) {
  p.sigma0 = m.number_or("sigma0", p.sigma0, Bound::kPositive);
  p.alpha = m.number_or("alpha", p.alpha, Bound::kUnitInterval);
  p.beta = m.number_or("beta", p.beta, Bound::kUnitInterval);
  p.impact_sigma = m.number_or("impact_sigma", p.impact_sigma, Bound::kNonNegative);
  p.spread_gain = m.number_or("spread_gain", p.spread_gain, Bound::kNonNegative);
  p.joint_velocity_noise =
      m.number_or("joint_velocity_noise", p.joint_velocity_noise, Bound::kNonNegative);
  p.min_contact_probability =
      m.number_or("min_contact_probability", p.min_contact_probability, Bound::kUnitInterval);
  if (auto v = m.find("min_stance_legs")) {
    p.min_stance_legs = read_int_in(
        *v, 1, num_legs, "in 1.." + std::to_string(num_legs) + ", the robot's number of legs");
  }
  p.max_speed = m.number_or("max_speed", p.max_speed, Bound::kPositive);
  p.slip_gate = m.number_or("slip_gate", p.slip_gate, Bound::kPositive);
  p.sole_rate_sigma = m.number_or("sole_rate_sigma", p.sole_rate_sigma, Bound::kPositive);
  p.sole_max_rate = m.number_or("sole_max_rate", p.sole_max_rate, Bound::kPositive);
  read_choice<JointVelocitySource>(m, "joint_velocity_source",
                                   {{"drives", JointVelocitySource::kDrives},
                                    {"differentiated", JointVelocitySource::kDifferentiated}},
                                   p.joint_velocity_source);
  p.joint_velocity_filter_s =
      m.number_or("joint_velocity_filter_s", p.joint_velocity_filter_s, Bound::kNonNegative);
  if (p.joint_velocity_filter_s > 1.0) m.fail_at("joint_velocity_filter_s", "must be at most 1 s");
}

void read_gating(const MapReader& m, GatingParams& p) {
  p.chi2_1dof = m.number_or("chi2_1dof", p.chi2_1dof, Bound::kPositive);
  p.chi2_3dof = m.number_or("chi2_3dof", p.chi2_3dof, Bound::kPositive);
  p.chi2_4dof = m.number_or("chi2_4dof", p.chi2_4dof, Bound::kPositive);
  p.chi2_6dof = m.number_or("chi2_6dof", p.chi2_6dof, Bound::kPositive);
  p.max_refused_s = m.number_or("max_refused_s", p.max_refused_s, Bound::kPositive);
  if (p.max_refused_s > 60.0) m.fail_at("max_refused_s", "must be at most 60 s");
}

void read_corrections(const MapReader& m, CorrectionParams& p) {
  if (auto v = m.find("max_refilter_steps_per_tick")) {
    p.max_refilter_steps_per_tick =
        read_int_in(*v, 2, 1'000'000'000, ">= 2 (catch-up needs B > 1)");
  }
  p.future_tolerance_s =
      m.number_or("future_tolerance_s", p.future_tolerance_s, Bound::kNonNegative);
  if (p.future_tolerance_s > 10.0) m.fail_at("future_tolerance_s", "must be at most 10 s");
  if (auto v = m.find("max_in_flight")) p.max_in_flight = read_int_in(*v, 1, 4096, "in 1..4096");
  if (auto v = m.find("max_consecutive_aicp_gated"))
    p.max_consecutive_aicp_gated = read_int_in(*v, 0, 1'000'000, "in 0..1000000");
  read_choice<AicpFusion>(m, "aicp_fusion",
                          {{"position_orientation", AicpFusion::kPositionOrientation},
                           {"position_yaw", AicpFusion::kPositionYaw}},
                          p.aicp_fusion);
}

}  // namespace

EstimatorParams read_estimator_section(const MapReader& m, const RobotModel& robot) {
  EstimatorParams p;  // the defaults of params.hpp
  p.gravity = m.number_or("gravity", p.gravity, Bound::kPositive);
  p.nominal_dt_s = m.number_or("nominal_dt_s", p.nominal_dt_s, Bound::kPositive);
  p.max_dt_s = m.number_or("max_dt_s", p.max_dt_s, Bound::kPositive);
  if (p.max_dt_s < p.nominal_dt_s) {
    m.fail_at(m.has("max_dt_s") ? "max_dt_s" : "nominal_dt_s",
              "max_dt_s (" + format_number(p.max_dt_s) + " s) must be >= nominal_dt_s (" +
                  format_number(p.nominal_dt_s) + " s)");
  }
  p.history_span_s = m.number_or("history_span_s", p.history_span_s, Bound::kPositive);

  read_choice<BiasMode>(
      m, "bias_mode", {{"hold", BiasMode::kHold}, {"estimate", BiasMode::kEstimate}}, p.bias_mode);

  const MapReader noise =
      m.optional_map("imu_noise", {"preset", "gyro_noise_density", "accel_noise_density",
                                   "gyro_bias_random_walk", "accel_bias_random_walk",
                                   "position_random_walk", "lo_bias_random_walk_horizontal",
                                   "lo_bias_random_walk_vertical", "lo_bias_window_s"});
  // A preset first (the IMU's data sheet or Allan fit); the keys given beside it override it.
  if (auto v = noise.find("preset")) {
    const std::string name = v->string();
    const ImuPreset* preset = find_imu_preset(name);
    if (preset == nullptr)
      v->fail("unknown IMU preset '" + name + "' (known: " + imu_preset_names() + ")");
    apply_imu_preset(*preset, p.imu, p.imu_limits);
  }
  read_imu_noise(noise, p.imu);
  {
    const MapReader lim = m.optional_map("imu_limits", {"max_angular_rate", "max_specific_force"});
    p.imu_limits.max_angular_rate =
        lim.number_or("max_angular_rate", p.imu_limits.max_angular_rate, Bound::kPositive);
    p.imu_limits.max_specific_force =
        lim.number_or("max_specific_force", p.imu_limits.max_specific_force, Bound::kPositive);
  }
  read_init(m.optional_map("init", {"stationary_duration_s", "max_gyro_std", "max_accel_std",
                                    "standing", "max_feet_motion_m", "sigma_position",
                                    "sigma_velocity", "sigma_roll_pitch_deg", "sigma_yaw_deg",
                                    "sigma_accel_bias", "sigma_gyro_bias", "level_mount_from_feet",
                                    "max_mount_correction_deg", "min_feet_spread_m"}),
            p.init);
  read_contact(
      m.optional_map("contact", {"force_source", "model", "beta0", "beta1", "schmitt_low_n",
                                 "schmitt_high_n", "impact_force_rate", "impact_hold_s"}),
      p.contact);
  read_leg_odometry(
      m.optional_map(
          "leg_odometry",
          {"sigma0", "alpha", "beta", "impact_sigma", "spread_gain", "joint_velocity_noise",
           "joint_velocity_source", "joint_velocity_filter_s", "min_contact_probability",
           "min_stance_legs", "max_speed", "slip_gate", "sole_rate_sigma", "sole_max_rate"}),
      p.leg_odometry, robot.num_legs);
  if (const MapReader g =
          m.optional_map("gating", {"chi2_1dof", "chi2_3dof", "chi2_4dof", "chi2_6dof",
                                    "max_refused_s", "max_consecutive_refusals"});
      g.has("max_consecutive_refusals")) {
    g.fail_at("max_consecutive_refusals",
              "replaced by max_refused_s, in seconds (50 refusals at 1 kHz: 0.05)");
  }
  read_gating(m.optional_map("gating",
                             {"chi2_1dof", "chi2_3dof", "chi2_4dof", "chi2_6dof", "max_refused_s"}),
              p.gating);
  read_corrections(
      m.optional_map("corrections", {"max_refilter_steps_per_tick", "future_tolerance_s",
                                     "max_in_flight", "aicp_fusion", "max_consecutive_aicp_gated"}),
      p.corrections);
  return p;
}

}  // namespace legato::config::detail
