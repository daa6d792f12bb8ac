#include "legato/sim/camera_stream.hpp"

#include <filesystem>
#include <stdexcept>

#include "dataset_files.hpp"

namespace legato::sim {
CameraStreamWriter::CameraStreamWriter(std::string dir, const StereoCameraSpec& spec)
    : dir_(std::move(dir)), spec_(spec) {
  std::error_code ec;
  std::filesystem::remove(dir_ + "/dataset.yaml", ec);
  std::filesystem::remove_all(dir_ + "/camera", ec);
  std::filesystem::create_directories(dir_ + "/camera/grey", ec);
  std::filesystem::create_directories(dir_ + "/camera/depth", ec);
  if (ec || !std::filesystem::is_directory(dir_ + "/camera/depth"))
    throw std::runtime_error("camera stream: cannot create " + dir_ + "/camera: " + ec.message());
}

CameraStreamWriter::~CameraStreamWriter() {
  if (frames_ != nullptr) std::fclose(frames_);
}

void CameraStreamWriter::write_images(long index, const CameraFrame& frame) {
  const std::string name = files::frame_file_name(index);
  files::write_pgm8(dir_ + "/camera/grey/" + name, frame.width, frame.height, frame.grey);
  files::write_pgm16_mm(dir_ + "/camera/depth/" + name, frame.width, frame.height, frame.depth,
                        scratch_);
}

void CameraStreamWriter::open() {
  const std::string csv = dir_ + "/camera/frames.csv";
  frames_ = std::fopen(csv.c_str(), "w");
  if (frames_ == nullptr) throw std::runtime_error("camera stream: cannot write " + csv);
  std::fputs(files::kFramesCsvHeader, frames_);
  std::fflush(frames_);
  // dataset.yaml last, under a temporary name first: once it is there, so is the rest.
  const std::string yaml = dir_ + "/dataset.yaml";
  {
    files::File f(yaml + ".tmp", "w", "camera stream");
    std::fprintf(f.get(),
                 "# legato camera stream (legato-sim play --camera-stream; docs/simulator.md)\n"
                 "format_version: 1\nlive: true\nclock: CLOCK_MONOTONIC\n");
    files::write_camera_yaml(f.get(), spec_);
    f.close();
  }
  std::error_code ec;
  std::filesystem::rename(yaml + ".tmp", yaml, ec);
  if (ec) throw std::runtime_error("camera stream: cannot write " + yaml + ": " + ec.message());
}

void CameraStreamWriter::publish(long index, std::int64_t capture_ns, std::int64_t arrival_ns,
                                 double ambient, double blur_px) {
  if (frames_ == nullptr) return;
  files::write_frame_row(frames_, index, capture_ns, arrival_ns, ambient, blur_px);
  std::fflush(frames_);
}

void CameraStreamWriter::finish() {
  if (frames_ == nullptr) return;
  std::fputs("end\n", frames_);
  std::fclose(frames_);
  frames_ = nullptr;
}

}  // namespace legato::sim
