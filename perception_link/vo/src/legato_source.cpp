// legato's own layout (`legato-sim record`, docs/dataset.md): dataset.yaml (camera: intrinsics,
// depth_noise_k, t_base_cam, R_base_cam), camera/frames.csv, camera/grey/*.pgm (8 bit) and
// camera/depth/*.pgm (16 bit, mm, 0 = none). With `live: true` in dataset.yaml (a stream of
// `legato-sim play --camera-stream`) frames.csv is followed as it grows, up to its `end` row.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "legato/vo/frame_source.hpp"

namespace legato::vo {
namespace {

struct FrameEntry {
  std::int64_t t_ns;
  std::string grey, depth;
};

/// A row of camera/frames.csv: index, capture_ns, arrival_ns, ambient, blur_px, grey, depth.
/// False for the header and malformed rows.
bool parse_row(const std::string& line, FrameEntry& e) {
  std::vector<std::string> col;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) col.push_back(x);
  if (col.size() < 7) return false;
  try {
    e = FrameEntry{std::stoll(col[1]), col[5], col[6]};
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

/// Reads frame `e` of the sequence in `dir`.
ReadResult read_entry(const std::string& dir, const FrameEntry& e, SourceFrame& out,
                      std::string& error) {
  out.capture_ns = e.t_ns;
  out.name = dir + "/camera/" + e.grey;
  out.grey = read_grey(out.name, error);
  if (out.grey.empty()) return ReadResult::kSkipped;
  out.depth = read_depth16(dir + "/camera/" + e.depth, 0.001, "PGM (mm)", error);
  return out.depth.empty() ? ReadResult::kSkipped : ReadResult::kFrame;
}

class LegatoSource final : public FrameSource {
 public:
  LegatoSource(std::string dir, std::vector<FrameEntry> e, const SourceInfo& info)
      : dir_(std::move(dir)), entries_(std::move(e)) {
    info_ = info;
    info_.frames = entries_.size();
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    if (index_ >= entries_.size()) return ReadResult::kEnd;
    return read_entry(dir_, entries_[index_++], out, error);
  }

 private:
  std::string dir_;
  std::vector<FrameEntry> entries_;
  std::size_t index_ = 0;
};

/// A live stream: frames.csv is read as it grows. A row counts once its newline is there (the
/// writer appends whole rows). When several frames are waiting (the VO fell behind) only the
/// newest is read, as a camera driver's ring would; the others are counted as dropped.
class LiveLegatoSource final : public FrameSource {
 public:
  LiveLegatoSource(std::string dir, const SourceInfo& info)
      : dir_(std::move(dir)), csv_(dir_ + "/camera/frames.csv") {
    info_ = info;
    info_.live = true;
    info_.frames = 0;
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    using Clock = std::chrono::steady_clock;
    const auto give_up = Clock::now() + std::chrono::duration<double>(idle_timeout_s_);
    std::string line;
    while (!end_seen_) {
      if (stop_ != nullptr && stop_->load()) return ReadResult::kEnd;
      std::optional<FrameEntry> newest;
      while (read_line(line)) {
        if (line == "end") {
          end_seen_ = true;
          break;
        }
        FrameEntry e;
        if (!parse_row(line, e)) continue;  // the header
        if (newest) ++dropped_;
        newest = e;
      }
      if (newest) {
        if (newest->t_ns <= last_ns_) {
          error = csv_ + ": frame " + newest->grey + " is not after the previous frame";
          return ReadResult::kSkipped;
        }
        last_ns_ = newest->t_ns;
        return read_entry(dir_, *newest, out, error);
      }
      if (end_seen_) break;
      if (Clock::now() > give_up) {
        char waited[32];
        std::snprintf(waited, sizeof waited, "%.1f", idle_timeout_s_);
        error =
            csv_ + ": no new frame for " + waited + " s: the stream stopped without its end row";
        return ReadResult::kEnd;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return ReadResult::kEnd;
  }
  [[nodiscard]] std::uint64_t dropped() const override { return dropped_; }
  void set_idle_timeout(double seconds) override { idle_timeout_s_ = seconds; }

 private:
  /// The next whole row, if there is one yet.
  bool read_line(std::string& line) {
    if (!in_.is_open()) {
      in_.open(csv_);
      if (!in_.is_open()) return false;
    }
    in_.clear();
    const std::streampos at = in_.tellg();
    if (std::getline(in_, line) && !in_.eof()) return true;
    in_.clear();
    in_.seekg(at);  // a partial row (or none): read it again when it is complete
    return false;
  }

  std::string dir_, csv_;
  std::ifstream in_;
  std::int64_t last_ns_ = 0;
  std::uint64_t dropped_ = 0;
  bool end_seen_ = false;
  double idle_timeout_s_ = 20.0;  // no new row for this long: the stream stopped
};

}  // namespace

std::unique_ptr<FrameSource> open_legato_source(const std::string& dir, std::string& error) {
  SourceInfo info;
  info.layout = "legato";
  bool live = false;
  try {
    const YAML::Node root = YAML::LoadFile(dir + "/dataset.yaml");
    const YAML::Node c = root["camera"];
    if (!c) {
      error = dir + "/dataset.yaml: no camera section (recorded with --no-camera?)";
      return nullptr;
    }
    info.camera = {c["width"].as<int>(), c["height"].as<int>(), c["fx"].as<double>(),
                   c["fy"].as<double>(), c["cx"].as<double>(),  c["cy"].as<double>()};
    info.depth_noise_k = c["depth_noise_k"].as<double>();
    const auto t = c["t_base_cam"].as<std::vector<double>>();
    const auto R = c["R_base_cam"].as<std::vector<double>>();
    if (t.size() != 3 || R.size() != 9 || !info.camera.valid()) {
      error = dir +
              "/dataset.yaml: camera needs width, height, fx, fy, cx, cy, t_base_cam (3) "
              "and R_base_cam (9)";
      return nullptr;
    }
    for (int i = 0; i < 3; ++i) {
      info.mounting.t_base_cam[i] = t[static_cast<std::size_t>(i)];
      for (int j = 0; j < 3; ++j) {
        const int k = 3 * i + j;
        info.mounting.R_base_cam(i, j) = R[static_cast<std::size_t>(k)];
      }
    }
    live = root["live"] && root["live"].as<bool>();
  } catch (const YAML::Exception& e) {
    error = dir + "/dataset.yaml: " + e.what();
    return nullptr;
  }
  if (live) return std::make_unique<LiveLegatoSource>(dir, info);
  std::ifstream f(dir + "/camera/frames.csv");
  std::vector<FrameEntry> entries;
  std::string line;
  while (std::getline(f, line)) {
    FrameEntry e;
    if (!parse_row(line, e)) continue;  // the header, or a malformed row
    if (!entries.empty() && e.t_ns <= entries.back().t_ns) continue;
    entries.push_back(e);
  }
  if (entries.empty()) {
    error = dir + "/camera/frames.csv: no frames";
    return nullptr;
  }
  return std::make_unique<LegatoSource>(dir, std::move(entries), info);
}

}  // namespace legato::vo
