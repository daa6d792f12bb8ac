#include "dataset_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace legato::sim::files {

File::File(const std::string& path, const char* mode, const char* what)
    : path_(path), what_(what), f_(std::fopen(path.c_str(), mode)) {
  if (f_ == nullptr) throw std::runtime_error(what_ + ": cannot write " + path);
}

File::~File() {
  if (f_ != nullptr) std::fclose(f_);
}

void File::close() {
  const bool bad = std::ferror(f_) != 0;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (bad || close_failed) throw std::runtime_error(what_ + ": write failed: " + path_);
}

void write_exact(std::FILE* f, double v, bool comma) {
  char buf[40];
  char* p = buf;
  if (comma) *p++ = ',';
  p = std::to_chars(p, buf + sizeof buf, v).ptr;
  std::fwrite(buf, 1, static_cast<std::size_t>(p - buf), f);
}

void write_pgm8(const std::string& path, int w, int h, const std::vector<std::uint8_t>& px) {
  File f(path, "wb");
  std::fprintf(f.get(), "P5\n%d %d\n255\n", w, h);
  std::fwrite(px.data(), 1, px.size(), f.get());
  f.close();
}

void write_pgm16_mm(const std::string& path, int w, int h, const std::vector<float>& depth,
                    std::vector<std::uint8_t>& scratch) {
  scratch.resize(depth.size() * 2);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double mm = std::round(static_cast<double>(depth[i]) * 1000.0);
    const auto v = static_cast<std::uint16_t>(std::clamp(mm, 0.0, 65535.0));
    scratch[2 * i] = static_cast<std::uint8_t>(v >> 8);  // PGM 16-bit is big-endian
    scratch[2 * i + 1] = static_cast<std::uint8_t>(v & 0xff);
  }
  File f(path, "wb");
  std::fprintf(f.get(), "P5\n%d %d\n65535\n", w, h);
  std::fwrite(scratch.data(), 1, scratch.size(), f.get());
  f.close();
}

std::string frame_file_name(long index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06ld.pgm", index);
  return name;
}

void write_frame_row(std::FILE* f, long index, std::int64_t capture_ns, std::int64_t arrival_ns,
                     double ambient, double blur_px) {
  const std::string name = frame_file_name(index);
  std::fprintf(f, "%ld,%lld,%lld,%.4f,%.3f,grey/%s,depth/%s\n", index,
               static_cast<long long>(capture_ns), static_cast<long long>(arrival_ns), ambient,
               blur_px, name.c_str(), name.c_str());
}

void write_camera_yaml(std::FILE* f, const StereoCameraSpec& s) {
  const Mat3& R = s.R_base_cam;
  std::fprintf(f,
               "camera:\n  width: %d\n  height: %d\n  fx: %.4f\n  fy: %.4f\n  cx: %.4f\n"
               "  cy: %.4f\n  baseline_m: %.3f\n  rate_hz: %.2f\n  latency_s: %.3f\n"
               "  depth_noise_k: %.5f\n  t_base_cam: [%.4f, %.4f, %.4f]\n"
               "  R_base_cam: [%.9f, %.9f, %.9f, %.9f, %.9f, %.9f, %.9f, %.9f, %.9f]\n",
               s.width, s.height, s.fx, s.fy, s.cx, s.cy, s.baseline, s.rate_hz, s.latency_s,
               s.depth_noise_k, s.t_base_cam.x(), s.t_base_cam.y(), s.t_base_cam.z(), R(0, 0),
               R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}

void write_lidar_yaml(std::FILE* f, const SpinningLidarSpec& s) {
  std::fprintf(f,
               "lidar:\n  scan_rate_hz: %.1f\n  beams: %d\n  fov_rad: %.9f\n"
               "  min_range_m: %.2f\n  max_range_m: %.1f\n  range_sigma_m: %.3f\n"
               "  spindle_rpm: %.1f\n  t_base_spindle: [%.4f, %.4f, %.4f]\n",
               s.scan_rate_hz, s.beams, s.fov_rad, s.min_range, s.max_range, s.range_sigma,
               s.spindle_rpm, s.t_base_spindle.x(), s.t_base_spindle.y(), s.t_base_spindle.z());
}

void write_scan_row(std::FILE* f, long index, const LidarScan& scan) {
  std::fprintf(f, "%ld,%lld,%lld,%.9f,%.9f,%zu\n", index,
               static_cast<long long>(scan.start_time_ns),
               static_cast<long long>(scan.beam_period_ns), scan.spindle_angle_start,
               scan.spindle_rate, scan.ranges.size());
}

void write_lidar_ranges(std::FILE* f, const std::vector<float>& ranges) {
  for (float x : ranges) {
    std::uint32_t bits = 0;
    static_assert(sizeof(bits) == sizeof(x));
    std::memcpy(&bits, &x, sizeof(bits));
    const std::uint8_t b[4] = {
        static_cast<std::uint8_t>(bits), static_cast<std::uint8_t>(bits >> 8),
        static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 24)};
    std::fwrite(b, 1, 4, f);
  }
}

}  // namespace legato::sim::files
