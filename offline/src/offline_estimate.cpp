#include "legato/offline/offline_estimate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "legato/offline/naive_odometry.hpp"
#include "legato/offline/truth_stream.hpp"

namespace legato::offline {
namespace {

/// The median step of the first 1000 samples of imu.csv, s (0 with fewer than two).
double median_imu_period(const std::string& path) {
  RefusalLog quiet;
  ImuStream imu(path, quiet);
  ImuSample s;
  std::vector<TimeNs> steps;
  TimeNs last = 0;
  bool first = true;
  while (steps.size() < 1000 && imu.next(s)) {
    if (!first) steps.push_back(s.time_ns - last);
    last = s.time_ns;
    first = false;
  }
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return 1e-9 * static_cast<double>(steps[steps.size() / 2]);
}

/// The estimator of the run: the config's, with the re-filtering budget asked for, and the IMU
/// period of the data when the config does not give one.
EstimatorParams run_params(const config::RobotConfig& robot, const DatasetInfo& info,
                           const EstimateOptions& o, EstimateResult& r) {
  EstimatorParams p = robot.estimator;
  if (o.refilter_budget > 0) p.corrections.max_refilter_steps_per_tick = o.refilter_budget;
  if (!robot.nominal_dt_given) {
    const double dt = median_imu_period(info.dir + "/imu.csv");
    if (dt > 0.0) {
      if (dt > p.max_dt_s)
        throw DatasetError(info.dir + "/imu.csv: the IMU's median period (" + std::to_string(dt) +
                           " s) is longer than estimator.max_dt_s (" + std::to_string(p.max_dt_s) +
                           " s): set max_dt_s to a few periods");
      p.nominal_dt_s = dt;
      r.nominal_dt_from_data = true;
    }
  }
  r.nominal_dt_s = p.nominal_dt_s;
  return p;
}

void check_rates(const EstimateResult& r, const EstimatorParams& p,
                 std::vector<std::string>& warnings) {
  if (r.imu_period_median_s <= 0.0) return;
  const double ratio = r.imu_period_median_s / p.nominal_dt_s;
  if (ratio > 1.25 || ratio < 0.8) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the IMU's median period is %.4g s but estimator.nominal_dt_s is %.4g s: "
                  "samples are counted late (flag imu_gap) and noise is scaled for the wrong "
                  "rate; set estimator.nominal_dt_s: %.4g",
                  r.imu_period_median_s, p.nominal_dt_s, r.imu_period_median_s);
    warnings.emplace_back(text);
  }
}

}  // namespace

void TrajectoryMetrics::evaluate() {
  eval::express_in_truth_world(estimate, truth);
  distance_m = eval::path_length_m(truth);
  ddt = eval::drift_per_distance_traveled(estimate, truth);
  ate = eval::absolute_trajectory_error(estimate, truth);
  ate_yaw = eval::absolute_trajectory_error_yaw(estimate, truth);
  rpe = eval::relative_pose_error(estimate, truth, 1.0);
  end_point_drift_cm_per_m = eval::end_point_drift_cm_per_m(estimate, truth);
}

EstimateResult run_estimate(const config::RobotConfig& robot, const std::string& dataset_dir,
                            const EstimateOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  EstimateResult r;
  r.info = read_dataset_info(dataset_dir);
  r.refusals.on_message = o.on_refusal;
  r.num_legs = robot.robot.num_legs;
  for (int l = 0; l < r.num_legs; ++l)
    r.leg_names[static_cast<std::size_t>(l)] =
        std::string(robot.robot.legs[static_cast<std::size_t>(l)].name_view());

  SampleAssembly samples(robot, r.info, o.assembly, r.refusals);
  r.max_joint_age_s = samples.max_joint_age_s();
  std::unique_ptr<CorrectionStream> corrections;
  if (r.info.has_corrections)
    corrections = std::make_unique<CorrectionStream>(r.info.dir + "/corrections.csv", r.refusals);
  std::unique_ptr<TruthStream> truth;
  if (!o.truth_file.empty()) truth = std::make_unique<TruthStream>(o.truth_file, r.refusals);
  std::unique_ptr<NaiveOdometry> baseline;
  if (truth && r.info.has_orientation && r.info.has_contacts) {
    // Its own readers of the files, and refusals of its own: the estimator's are not counted twice.
    baseline = std::make_unique<NaiveOdometry>(robot, r.info, r.baseline_refusals);
  }

  const EstimatorParams params = run_params(robot, r.info, o, r);
  auto est = std::make_unique<Estimator>(robot.robot, params);
  const auto bin_ns = static_cast<TimeNs>(std::llround(1e9 / std::clamp(o.eval_rate_hz, 1.0, 1e4)));
  std::optional<TimedCorrection> next_correction;
  bool corrections_done = !corrections;
  std::vector<TimeNs> periods;
  periods.reserve(1000);
  std::array<bool, kMaxLegs> in_contact{};
  std::array<long, kMaxLegs> contact_ticks{};
  long last_bin = -1;
  double next_progress = 0.01;
  ImuSample imu;
  JointSample joints;
  BaseStateEstimate published;
  while (samples.next(imu, joints)) {
    if (r.imu.used == 0) {
      r.first_ns = imu.time_ns;
    } else if (periods.size() < 1000) {
      periods.push_back(imu.time_ns - r.last_ns);
    }
    r.last_ns = imu.time_ns;
    ++r.imu.used;
    est->tick(imu, joints, [&](const BaseStateEstimate& e) { published = e; });
    if (o.on_published) o.on_published(published);
    // Corrections that have arrived by now reach the estimator after this tick, as on the
    // robot (the RT loop drains the link's ring after the update).
    while (!corrections_done) {
      if (!next_correction) {
        TimedCorrection c;
        if (!corrections->next(c)) {
          corrections_done = true;
          break;
        }
        next_correction = c;
        ++r.corrections.read;
        ++(c.correction.source == CorrectionSource::kAicp ? r.corrections.aicp : r.corrections.vo);
      }
      if (next_correction->arrival_ns > imu.time_ns) break;
      if (est->attach_correction(next_correction->correction) == AttachResult::kAttached) {
        ++r.corrections.attached;
      } else {
        ++r.corrections.refused;
      }
      next_correction.reset();
    }
    const long bin = static_cast<long>((imu.time_ns - r.first_ns) / bin_ns);
    const bool first_of_bin = bin != last_bin;
    last_bin = bin;
    if (published.status == EstimatorStatus::kRunning) {
      if (r.running_since_ns == 0) r.running_since_ns = imu.time_ns;
      ++r.ticks_running;
      for (int l = 0; l < r.num_legs; ++l) {
        const auto lu = static_cast<std::size_t>(l);
        const FootObservation& f = est->feet()[lu];
        const bool c = f.valid && f.contact.probability >= 0.5;
        if (c) ++contact_ticks[lu];
        if (c && !in_contact[lu]) ++r.touchdowns[lu];
        in_contact[lu] = c;
      }
      // The first sample of each bin (whether or not the estimator ran at the bin's earlier
      // samples): 1 kHz data keeps every tenth tick, as legato-sim run does.
      if (truth && first_of_bin) {
        eval::PosePoint t;
        if (truth->at(imu.time_ns, t)) {
          r.metrics.estimate.push_back(
              {published.time_ns, published.position, published.orientation});
          r.metrics.truth.push_back(t);
          eval::PosePoint b;
          if (baseline && baseline->update(joints, imu.time_ns, b)) {
            r.baseline.estimate.push_back(b);
            r.baseline.truth.push_back(t);
          }
        }
      }
    }
    if (o.on_progress && samples.fraction_read() >= next_progress) {
      o.on_progress(samples.fraction_read());
      next_progress = samples.fraction_read() + 0.01;
    }
  }
  if (next_correction) ++r.corrections.pending;
  if (corrections) {
    TimedCorrection c;
    while (corrections->next(c)) {
      ++r.corrections.read;
      ++(c.correction.source == CorrectionSource::kAicp ? r.corrections.aicp : r.corrections.vo);
      ++r.corrections.pending;
    }
  }
  r.imu = samples.imu_stats();
  r.joints = samples.joint_stats();
  if (const StreamStats* c = samples.contact_stats()) r.contacts = *c;
  if (truth) r.truth = truth->stats();
  r.samples_without_joints = samples.samples_without_joints();
  r.counters = est->counters();
  r.mount_levelling = est->mount_levelling();
  r.data_duration_s = 1e-9 * static_cast<double>(r.last_ns - r.first_ns);
  for (int l = 0; l < r.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    r.stance_share[lu] = r.ticks_running > 0 ? static_cast<double>(contact_ticks[lu]) /
                                                   static_cast<double>(r.ticks_running)
                                             : 0.0;
  }
  if (!periods.empty()) {
    std::nth_element(periods.begin(), periods.begin() + static_cast<long>(periods.size() / 2),
                     periods.end());
    r.imu_period_median_s = 1e-9 * static_cast<double>(periods[periods.size() / 2]);
  }
  check_rates(r, params, r.warnings);
  r.has_truth = r.metrics.estimate.size() >= 2;
  if (r.has_truth) r.metrics.evaluate();
  r.has_baseline = r.has_truth && r.baseline.estimate.size() >= 2;
  if (r.has_baseline) r.baseline.evaluate();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace legato::offline
