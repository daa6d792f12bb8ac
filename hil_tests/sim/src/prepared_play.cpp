#include "legato/sim/prepared_play.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

namespace legato::sim {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[9] = "LGTPLAY1";
constexpr const char* kRunFile = "run.bin";
// The fewest bytes a sample, a camera frame and a LIDAR line take in the file: a count the rest
// of the file cannot hold is damage, refused before anything is allocated for it.
constexpr std::uint64_t kLegBytes = 3 * kMaxJointsPerLeg * 8 + 1;
constexpr std::uint64_t kTickBytes = 8 + 48 + 8 + kLegBytes * kMaxLegs + 56;
constexpr std::uint64_t kFrameBytes = 24;
constexpr std::uint64_t kLineBytes = 40;

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
    if (f_ == nullptr) throw std::runtime_error("prepared play: cannot write " + path);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() {
    if (f_ != nullptr) std::fclose(f_);
  }
  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    bytes(&v, sizeof v);
  }
  template <typename Derived>
  void put_vec(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) put(static_cast<double>(m(i)));
  }
  void bytes(const void* p, std::size_t n) {
    if (n != 0 && std::fwrite(p, 1, n, f_) != n)
      throw std::runtime_error("prepared play: cannot write " + path_);
  }
  void close() {
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) throw std::runtime_error("prepared play: cannot write " + path_);
  }

 private:
  std::string path_;
  std::FILE* f_;
};

/// Reads what Writer wrote; every get is false once the file ends early.
class Reader {
 public:
  explicit Reader(const std::string& path) : f_(std::fopen(path.c_str(), "rb")) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    size_ = ec ? 0 : static_cast<std::uint64_t>(size);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() {
    if (f_ != nullptr) std::fclose(f_);
  }
  bool open() const { return f_ != nullptr; }
  template <typename T>
  bool get(T& v) {
    static_assert(std::is_arithmetic_v<T>);
    return bytes(&v, sizeof v);
  }
  template <typename Derived>
  bool get_vec(Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      double x = 0.0;
      if (!get(x)) return false;
      m(i) = x;
    }
    return true;
  }
  bool bytes(void* p, std::size_t n) {
    if (n == 0) return true;
    if (std::fread(p, 1, n, f_) != n) return false;
    read_ += n;
    return true;
  }
  /// A count of records of at least `each` bytes that the rest of the file can hold.
  bool count(std::uint64_t& n, std::uint64_t each) {
    return get(n) && read_ <= size_ && n <= (size_ - read_) / each;
  }

 private:
  std::FILE* f_;
  std::uint64_t size_ = 0;
  std::uint64_t read_ = 0;
};

void put_tick(Writer& w, const PlayTick& t) {
  w.put(static_cast<std::int64_t>(t.imu.time_ns));
  w.put_vec(t.imu.angular_rate);
  w.put_vec(t.imu.specific_force);
  w.put(static_cast<std::int64_t>(t.joints.time_ns));
  for (const LegJointSample& leg : t.joints.legs) {
    w.put_vec(leg.position);
    w.put_vec(leg.velocity);
    w.put_vec(leg.torque);
    w.put(static_cast<std::uint8_t>(leg.valid ? 1 : 0));
  }
  w.put_vec(t.position);
  w.put_vec(t.orientation.coeffs());  // x, y, z, w
}

bool get_tick(Reader& r, PlayTick& t) {
  std::int64_t imu_time = 0, joint_time = 0;
  if (!r.get(imu_time) || !r.get_vec(t.imu.angular_rate) || !r.get_vec(t.imu.specific_force) ||
      !r.get(joint_time))
    return false;
  t.imu.time_ns = imu_time;
  t.joints.time_ns = joint_time;
  for (LegJointSample& leg : t.joints.legs) {
    std::uint8_t valid = 0;
    if (!r.get_vec(leg.position) || !r.get_vec(leg.velocity) || !r.get_vec(leg.torque) ||
        !r.get(valid))
      return false;
    leg.valid = valid != 0;
  }
  Eigen::Vector4d q;
  if (!r.get_vec(t.position) || !r.get_vec(q)) return false;
  t.orientation.coeffs() = q;
  return true;
}

void copy_images(const fs::path& from, const fs::path& to) {
  for (const char* sub : {"camera/grey", "camera/depth"}) {
    fs::create_directories(to / sub);
    if (!fs::is_directory(from / sub)) continue;
    fs::copy(from / sub, to / sub,
             fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  }
}

}  // namespace

std::string file_digest(const std::string& path, bool skip_shm_name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::uint64_t h = 14695981039346656037ULL;
  auto add = [&h](const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(p[i]);
      h *= 1099511628211ULL;
    }
  };
  if (skip_shm_name) {
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream words(line);
      std::string first;
      words >> first;
      if (first == "shm_name:") continue;
      line.push_back('\n');
      add(line.data(), line.size());
    }
  } else {
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0)
      add(buf, static_cast<std::size_t>(in.gcount()));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void save_prepared_play(const std::string& dir, const std::string& key, const PreparedPlay& run,
                        const std::string& camera_dir) {
  // Written beside the folder and renamed: a folder that is there holds a whole run.
  const fs::path final_dir(dir);
  const fs::path tmp_dir = final_dir.string() + ".tmp";
  std::error_code ec;
  fs::remove_all(tmp_dir, ec);
  fs::create_directories(tmp_dir, ec);
  if (ec) throw std::runtime_error("prepared play: cannot create " + tmp_dir.string());
  Writer w((tmp_dir / kRunFile).string());
  w.bytes(kMagic, 8);
  w.put(static_cast<std::uint64_t>(key.size()));
  w.bytes(key.data(), key.size());
  w.put(static_cast<std::uint64_t>(run.ticks.size()));
  for (const PlayTick& t : run.ticks) put_tick(w, t);
  w.put(run.distance_m);
  w.put(static_cast<std::uint64_t>(run.frames.size()));
  for (const PlayFrame& f : run.frames) {
    w.put(static_cast<std::int64_t>(f.tick));
    w.put(f.ambient);
    w.put(f.blur_px);
  }
  w.put(static_cast<std::uint64_t>(run.lidar_lines.size()));
  for (const LidarScan& l : run.lidar_lines) {
    w.put(l.start_time_ns);
    w.put(l.beam_period_ns);
    w.put(l.spindle_angle_start);
    w.put(l.spindle_rate);
    w.put(static_cast<std::uint64_t>(l.ranges.size()));
    w.bytes(l.ranges.data(), l.ranges.size() * sizeof(float));
  }
  w.bytes(kMagic, 8);  // the end: a file cut short has no second one
  w.close();
  if (!camera_dir.empty()) copy_images(camera_dir, tmp_dir);
  fs::remove_all(final_dir, ec);
  fs::rename(tmp_dir, final_dir, ec);
  if (ec) throw std::runtime_error("prepared play: cannot write " + dir + ": " + ec.message());
}

bool load_prepared_play(const std::string& dir, const std::string& key, PreparedPlay& run,
                        const std::string& camera_dir, std::string& why) {
  run = PreparedPlay{};
  const fs::path path = fs::path(dir) / kRunFile;
  Reader r(path.string());
  if (!r.open()) {
    why = "no prepared run in " + dir;
    return false;
  }
  auto bad = [&](const char* what) {
    run = PreparedPlay{};
    why = std::string(what) + " in " + path.string();
    return false;
  };
  char magic[8];
  std::uint64_t n = 0;
  if (!r.bytes(magic, 8) || std::string(magic, 8) != std::string(kMagic, 8) || !r.count(n, 1))
    return bad("not a prepared run");
  std::string stored(n, '\0');
  if (!r.bytes(stored.data(), n)) return bad("a cut-short prepared run");
  if (stored != key) {
    why = "the run in " + dir + " was prepared with other options, config or program";
    return false;
  }
  if (!r.count(n, kTickBytes)) return bad("a bad sample count");
  run.ticks.resize(n);
  for (PlayTick& t : run.ticks)
    if (!get_tick(r, t)) return bad("a cut-short prepared run");
  if (!r.get(run.distance_m) || !r.count(n, kFrameBytes)) return bad("a bad camera frame count");
  run.frames.resize(n);
  for (PlayFrame& f : run.frames) {
    std::int64_t tick = 0;
    if (!r.get(tick) || !r.get(f.ambient) || !r.get(f.blur_px))
      return bad("a cut-short prepared run");
    f.tick = static_cast<long>(tick);
  }
  if (!r.count(n, kLineBytes)) return bad("a bad LIDAR line count");
  run.lidar_lines.resize(n);
  for (LidarScan& l : run.lidar_lines) {
    std::uint64_t beams = 0;
    if (!r.get(l.start_time_ns) || !r.get(l.beam_period_ns) || !r.get(l.spindle_angle_start) ||
        !r.get(l.spindle_rate) || !r.count(beams, sizeof(float)))
      return bad("a cut-short prepared run");
    l.ranges.resize(beams);
    if (!r.bytes(l.ranges.data(), beams * sizeof(float))) return bad("a cut-short prepared run");
  }
  if (!r.bytes(magic, 8) || std::string(magic, 8) != std::string(kMagic, 8))
    return bad("a cut-short prepared run");
  if (!camera_dir.empty()) {
    for (const char* sub : {"camera/grey", "camera/depth"}) {
      if (!run.frames.empty() && !fs::is_directory(fs::path(dir) / sub))
        return bad("no camera images beside the run");
    }
    copy_images(dir, camera_dir);
  }
  return true;
}

}  // namespace legato::sim
