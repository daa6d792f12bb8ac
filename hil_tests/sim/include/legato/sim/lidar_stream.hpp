#pragma once
// The simulated spinning LIDAR as a live stream for legato-perception's AICP (docs/simulator.md):
// a folder in legato's dataset layout, LIDAR part only (dataset.yaml with `live: true` and its
// lidar section, lidar/scans.csv, lidar/ranges.f32). Each line is appended at its arrival time
// (the end of its last beam), its times on this computer's CLOCK_MONOTONIC: the ranges first,
// flushed, then its row, so a line exists for the reader once its row's newline is there
// (legato/aicp/lidar_dataset.hpp). A row `end` closes the stream.
#include <cstdint>
#include <cstdio>
#include <string>

#include "legato/sim/spinning_lidar.hpp"

namespace legato::sim {

class LidarStreamWriter {
 public:
  /// Creates `dir` (emptied of an earlier stream's lidar/ and dataset.yaml) for lines of `spec`.
  /// Throws std::runtime_error when it cannot be written.
  LidarStreamWriter(std::string dir, const SpinningLidarSpec& spec);
  LidarStreamWriter(const LidarStreamWriter&) = delete;
  LidarStreamWriter& operator=(const LidarStreamWriter&) = delete;
  ~LidarStreamWriter();

  /// Opens the stream: scans.csv with its header and an empty ranges.f32, then dataset.yaml
  /// (its presence says the stream is ready).
  void open();
  /// Appends line `index`: `scan` with its start time already on CLOCK_MONOTONIC.
  void publish(long index, const LidarScan& scan);
  /// The `end` row: the reader stops after the lines published so far.
  void finish();

 private:
  std::string dir_;
  SpinningLidarSpec spec_;
  std::FILE* scans_ = nullptr;
  std::FILE* ranges_ = nullptr;
};

}  // namespace legato::sim
