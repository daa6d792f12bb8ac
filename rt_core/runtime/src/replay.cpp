#include "legato/runtime/replay.hpp"

#include <array>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/runtime/log_records.hpp"
#include "legato/runtime/log_writer.hpp"
#include "legato/runtime/state_publisher.hpp"

namespace legato::runtime {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_or_throw(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  return f;
}

template <typename T>
std::vector<T> read_records(std::FILE* f) {
  std::vector<T> out;
  T r{};
  while (std::fread(&r, sizeof r, 1, f) == 1) out.push_back(r);
  return out;
}

// Bit for bit, as 8-byte words (-0.0 and +0.0 differ; a NaN equals the same NaN).
bool same_bits(const StateRecord& a, const StateRecord& b) {
  std::array<std::uint64_t, sizeof(StateRecord) / 8> wa{}, wb{};
  std::memcpy(wa.data(), &a, sizeof a);
  std::memcpy(wb.data(), &b, sizeof b);
  return wa == wb;
}

}  // namespace

StateRecord estimator_fields(StateRecord r) {
  r.publish_ns = 0;
  r.flags &= 0xFFu;
  r.bus_fault_mask = 0;
  r.imu_missing = 0;
  return r;
}

std::vector<StateRecord> read_states(const std::string& path) {
  File f = open_or_throw(path);
  read_log_header(f.get(), path, "LEGATOST", sizeof(StateRecord));
  return read_records<StateRecord>(f.get());
}

ReplayResult replay_run(const std::string& dir, const ReplayOptions& options) {
  const std::string inputs_path = dir + "/inputs.bin";
  File inputs = open_or_throw(inputs_path);
  const std::string config_text =
      read_log_header(inputs.get(), inputs_path, "LEGATOIN", sizeof(TickInput));
  const config::LegatoConfig cfg =
      config::load_config_from_string(config_text, inputs_path + " (stored config)");
  const std::vector<TickInput> ticks = read_records<TickInput>(inputs.get());

  std::vector<CorrectionInput> corrections;
  const std::string corrections_path = dir + "/corrections.bin";
  if (File c{std::fopen(corrections_path.c_str(), "rb")}) {
    read_log_header(c.get(), corrections_path, "LEGATOCR", sizeof(CorrectionInput));
    corrections = read_records<CorrectionInput>(c.get());
  }

  ReplayResult result;
  std::vector<StateRecord> reference;
  const std::string states_path = dir + "/states.bin";
  if (File s{std::fopen(states_path.c_str(), "rb")}) {
    read_log_header(s.get(), states_path, "LEGATOST", sizeof(StateRecord));
    reference = read_records<StateRecord>(s.get());
    result.have_reference = true;
  }

  auto estimator = std::make_unique<Estimator>(cfg.robot, cfg.estimator);
  std::size_t next_correction = 0;
  std::size_t next_reference = 0;
  ImuSample imu;
  JointSample joints;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const TickInput& t = ticks[i];
    if (i > 0 && t.tick != ticks[i - 1].tick + 1)
      result.tick_gaps += t.tick - ticks[i - 1].tick - 1;
    while (next_correction < corrections.size() && corrections[next_correction].tick <= t.tick) {
      const Correction c = from_correction_input(corrections[next_correction]);
      ++next_correction;
      const bool wanted =
          c.source == CorrectionSource::kAicp ? options.aicp : options.visual_odometry;
      if (!wanted) {
        ++result.left_out;
        continue;
      }
      (void)estimator->attach_correction(c);
      ++result.corrections;
    }
    from_tick_input(t, imu, joints);
    StateRecord replayed{};
    estimator->tick(imu, joints,
                    [&](const BaseStateEstimate& e) { replayed = to_state_record(e, t.tick); });
    std::uint32_t stale = 0;
    for (int l = 0; l < cfg.robot.num_legs; ++l) {
      if (!joints.legs[static_cast<std::size_t>(l)].valid) stale |= 1u << l;
    }
    replayed.stale_legs_mask = stale;
    result.states.push_back(replayed);
    ++result.ticks;
    while (next_reference < reference.size() && reference[next_reference].tick < t.tick) {
      ++next_reference;
    }
    if (next_reference < reference.size() && reference[next_reference].tick == t.tick) {
      const StateRecord a = estimator_fields(reference[next_reference]);
      const StateRecord b = estimator_fields(replayed);
      ++result.compared;
      if (!same_bits(a, b) && result.first_mismatch == UINT64_MAX) {
        result.first_mismatch = t.tick;
      }
    }
  }
  return result;
}

void write_states_csv(const std::vector<StateRecord>& states, const std::string& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fprintf(f.get(),
               "time_ns,publish_ns,tick,status,flags,x,y,z,qw,qx,qy,qz,vx,vy,vz,"
               "stale_legs,bus_faults,imu_missing\n");
  for (const StateRecord& s : states) {
    std::fprintf(f.get(),
                 "%" PRId64 ",%" PRId64 ",%" PRIu64
                 ",%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%u,%u,%" PRIu64 "\n",
                 s.time_ns, s.publish_ns, s.tick, s.status, s.flags, s.position[0], s.position[1],
                 s.position[2], s.orientation[0], s.orientation[1], s.orientation[2],
                 s.orientation[3], s.velocity[0], s.velocity[1], s.velocity[2], s.stale_legs_mask,
                 s.bus_fault_mask, s.imu_missing);
  }
  if (std::fflush(f.get()) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace legato::runtime
