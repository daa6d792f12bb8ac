#include "legato/sim/lidar_stream.hpp"

#include <filesystem>
#include <stdexcept>

#include "dataset_files.hpp"

namespace legato::sim {

LidarStreamWriter::LidarStreamWriter(std::string dir, const SpinningLidarSpec& spec)
    : dir_(std::move(dir)), spec_(spec) {
  std::error_code ec;
  std::filesystem::remove(dir_ + "/dataset.yaml", ec);
  std::filesystem::remove_all(dir_ + "/lidar", ec);
  std::filesystem::create_directories(dir_ + "/lidar", ec);
  if (ec || !std::filesystem::is_directory(dir_ + "/lidar"))
    throw std::runtime_error("lidar stream: cannot create " + dir_ + "/lidar: " + ec.message());
}

LidarStreamWriter::~LidarStreamWriter() {
  if (scans_ != nullptr) std::fclose(scans_);
  if (ranges_ != nullptr) std::fclose(ranges_);
}

void LidarStreamWriter::open() {
  const std::string csv = dir_ + "/lidar/scans.csv", f32 = dir_ + "/lidar/ranges.f32";
  ranges_ = std::fopen(f32.c_str(), "wb");
  if (ranges_ == nullptr) throw std::runtime_error("lidar stream: cannot write " + f32);
  scans_ = std::fopen(csv.c_str(), "w");
  if (scans_ == nullptr) throw std::runtime_error("lidar stream: cannot write " + csv);
  std::fputs(files::kScansCsvHeader, scans_);
  std::fflush(scans_);
  // dataset.yaml last, under a temporary name first: once it is there, so is the rest.
  const std::string yaml = dir_ + "/dataset.yaml";
  {
    files::File f(yaml + ".tmp", "w", "lidar stream");
    std::fprintf(f.get(),
                 "# legato LIDAR stream (legato-sim play --lidar-stream; docs/simulator.md)\n"
                 "format_version: 1\nlive: true\nclock: CLOCK_MONOTONIC\n");
    files::write_lidar_yaml(f.get(), spec_);
    f.close();
  }
  std::error_code ec;
  std::filesystem::rename(yaml + ".tmp", yaml, ec);
  if (ec) throw std::runtime_error("lidar stream: cannot write " + yaml + ": " + ec.message());
}

void LidarStreamWriter::publish(long index, const LidarScan& scan) {
  if (scans_ == nullptr) return;
  files::write_lidar_ranges(ranges_, scan.ranges);
  std::fflush(ranges_);
  files::write_scan_row(scans_, index, scan);
  std::fflush(scans_);
}

void LidarStreamWriter::finish() {
  if (scans_ == nullptr) return;
  std::fputs("end\n", scans_);
  std::fclose(scans_);
  scans_ = nullptr;
  std::fclose(ranges_);
  ranges_ = nullptr;
}

}  // namespace legato::sim
