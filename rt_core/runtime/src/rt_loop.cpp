#include "legato/runtime/rt_loop.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "legato/runtime/link_bridge.hpp"

namespace legato::runtime {

using drivers::monotonic_now_ns;

RtLoop::RtLoop(Estimator& estimator, drivers::DeviceSet& devices, StatePublisher& publisher,
               RuntimeRings& rings, CorrectionRing& corrections, const LoopOptions& options)
    : estimator_(estimator),
      devices_(devices),
      publisher_(publisher),
      rings_(rings),
      corrections_(corrections),
      options_(options) {}

void RtLoop::run(const std::atomic<bool>& stop) {
  const TimeNs period = devices_.imu_period_ns();
  const auto watchdog =
      static_cast<TimeNs>(std::llround(options_.watchdog_periods * static_cast<double>(period)));
  const TimeNs start = monotonic_now_ns();
  TimeNs deadline = start + static_cast<TimeNs>(options_.startup_timeout_s * 1e9);
  TimeNs first_tick_ns = 0;
  bool have_imu = false;
  std::span<pollfd> fds = devices_.fds();
  while (!stop.load(std::memory_order_relaxed)) {
    TimeNs now = monotonic_now_ns();
    // At most 100 ms, so that a stop request is seen even while no bus has traffic.
    const TimeNs wait = std::min<TimeNs>(deadline > now ? deadline - now : 0, 100'000'000);
    timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    const int ready = ppoll(fds.data(), fds.size(), &ts, nullptr);
    const TimeNs wake = monotonic_now_ns();
    ++stats_.wakeups;
    if (ready < 0 && errno != EINTR) ++stats_.poll_errors;
    const std::size_t n = devices_.drain(arrivals_);
    for (std::size_t i = 0; i < n; ++i) {
      tick(arrivals_[i], wake);
      if (!have_imu) {
        have_imu = true;
        first_tick_ns = wake;
        push_event(rings_, wake, "first IMU sample: estimating");
      }
    }
    if (n > 0) {
      deadline = arrivals_[n - 1].rx_ns + watchdog;
      if (in_outage_) {
        in_outage_ = false;
        if (outage_reported_) {
          push_event(rings_, wake, "IMU samples back (%llu missed deadlines since start)",
                     static_cast<unsigned long long>(stats_.watchdog_expiries));
        }
      }
    } else if (wake >= deadline) {
      if (!have_imu) {
        stats_.imu_never_arrived = true;
        push_event(rings_, wake, "no IMU sample within %.1f s of start: check the IMU bus",
                   options_.startup_timeout_s);
        return;
      }
      on_watchdog(wake);
      deadline += period;
    }
    report_bus_changes(wake);
    if (options_.duration_s > 0.0 && have_imu &&
        static_cast<double>(wake - first_tick_ns) * 1e-9 >= options_.duration_s) {
      return;
    }
  }
}

void RtLoop::tick(const drivers::ImuArrival& a, TimeNs wake_ns) {
  const std::uint64_t tick = stats_.ticks;
  const TimeNs start_ns = monotonic_now_ns();
  // Corrections waiting from the perception link are attached before the step, so a replay that
  // attaches them at the same tick reproduces the run.
  Correction c;
  while (corrections_.pop(c)) {
    ++stats_.corrections_popped;
    rings_.corrections.push(to_correction_input(tick, c));
    (void)estimator_.attach_correction(c);
  }
  drivers::SampleAssembly& assembly = devices_.assembly();
  assembly.assemble(a.rx_ns, a.sample.time_ns, joints_);
  std::uint32_t stale = 0;
  for (int l = 0; l < kMaxLegs; ++l) {
    if (!joints_.legs[static_cast<std::size_t>(l)].valid) stale |= 1u << l;
  }
  stale &= (1u << estimator_.model().num_legs) - 1u;
  const std::uint32_t faults = devices_.fault_mask();
  TimeNs publish_ns = 0;
  estimator_.tick(a.sample, joints_, [&](const BaseStateEstimate& e) {
    StateRecord r = to_state_record(e, tick);
    if (stale != 0) r.flags |= kStateLegsStale;
    if (faults != 0) r.flags |= kStateBusFault;
    if (estimator_.refiltering()) r.flags |= kStateRefiltering;
    r.stale_legs_mask = stale;
    r.bus_fault_mask = faults;
    r.imu_missing = stats_.watchdog_expiries;
    publish_ns = monotonic_now_ns();
    r.publish_ns = publish_ns;
    publisher_.publish(r);
    last_ = r;
  });
  const TimeNs done = monotonic_now_ns();
  ++stats_.ticks;
  rings_.inputs.push(to_tick_input(tick, a.sample, joints_));
  rings_.states.push(last_);
  if (state_outbox_ != nullptr && tick % state_decimation_ == 0) {
    (void)state_outbox_->push(to_state_stream(last_));
  }
  TelemetryRecord t{};
  t.tick = tick;
  t.imu_rx_ns = a.rx_ns;
  t.wake_ns = wake_ns;
  t.start_ns = start_ns;
  t.publish_ns = publish_ns;
  t.done_ns = done;
  t.filter_steps = static_cast<std::uint32_t>(estimator_.last_tick_filter_steps());
  t.flags = last_.flags;
  rings_.telemetry.push(t);
  if (!said_running_ && estimator_.status() == EstimatorStatus::kRunning) {
    said_running_ = true;
    const MountLevelling& m = estimator_.mount_levelling();
    push_event(rings_, wake_ns,
               "estimator running; IMU mount from the feet: %s (plane %.2f deg off gravity, %d "
               "feet)",
               mount_levelling_name(m.outcome), m.angle_rad * 180.0 / M_PI, m.feet);
  }
  if (stale != last_stale_mask_) {
    push_event(rings_, wake_ns, "legs out of leg odometry (stale joints): mask 0x%x -> 0x%x",
               last_stale_mask_, stale);
    last_stale_mask_ = stale;
  }
}

void RtLoop::on_watchdog(TimeNs now_ns) {
  ++stats_.watchdog_expiries;
  if (!in_outage_) {
    in_outage_ = true;
    ++stats_.imu_outages;
    // At most one report per second: a flaky bus must not flood the event ring.
    outage_reported_ = now_ns - last_outage_report_ns_ >= 1'000'000'000;
    if (outage_reported_) {
      last_outage_report_ns_ = now_ns;
      push_event(rings_, now_ns,
                 "IMU sample missing (watchdog): publishing the last state flagged (outage %llu)",
                 static_cast<unsigned long long>(stats_.imu_outages));
    }
  }
  StateRecord r = last_;
  r.flags |= kStateImuMissing;
  r.imu_missing = stats_.watchdog_expiries;
  r.bus_fault_mask = devices_.fault_mask();
  if (r.bus_fault_mask != 0) r.flags |= kStateBusFault;
  r.publish_ns = monotonic_now_ns();
  publisher_.publish(r);
}

void RtLoop::report_bus_changes(TimeNs now_ns) {
  const std::uint32_t mask = devices_.fault_mask();
  if (mask == last_fault_mask_) return;
  for (std::size_t b = 0; b < devices_.num_buses(); ++b) {
    const std::uint32_t bit = 1u << b;
    if ((mask ^ last_fault_mask_) & bit) {
      push_event(rings_, now_ns, "bus %s (%s): %s", devices_.bus_name(b).c_str(),
                 devices_.bus(b).interface().c_str(), drivers::to_string(devices_.bus(b).state()));
    }
  }
  last_fault_mask_ = mask;
}

}  // namespace legato::runtime
