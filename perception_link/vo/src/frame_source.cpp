#include "legato/vo/frame_source.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "legato/vo/stereo_depth.hpp"

namespace legato::vo {

namespace fs = std::filesystem;

cv::Mat read_grey(const std::string& path, std::string& error) {
  if (!fs::exists(path)) {
    error = path + ": no such file";
    return {};
  }
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    error = path + ": cannot be decoded (" + e.what() + ")";
    return {};
  }
  if (img.empty()) {
    error = path + ": not a readable image (corrupt or unknown format)";
    return {};
  }
  if (img.depth() != CV_8U) {
    error = path + ": expected an 8-bit image";
    return {};
  }
  if (img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  return img;
}

cv::Mat read_depth16(const std::string& path, double metres_per_unit, const char* format,
                     std::string& error) {
  cv::Mat d;
  try {
    d = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& x) {
    error = path + ": cannot be decoded (" + x.what() + ")";
    return {};
  }
  if (d.empty() || d.type() != CV_16UC1) {
    error = path + ": expected a 16-bit depth " + format;
    return {};
  }
  cv::Mat metres;
  d.convertTo(metres, CV_32FC1, metres_per_unit);
  return metres;
}

ReadResult read_stereo_frame(const std::string& left, const std::string& right, StereoDepth& stereo,
                             SourceFrame& out, std::string& error) {
  const cv::Mat l = read_grey(left, error);
  if (l.empty()) return ReadResult::kSkipped;
  const cv::Mat r = read_grey(right, error);
  if (r.empty()) return ReadResult::kSkipped;
  if (!stereo.compute(l, r, out.grey, out.depth, error)) {
    error = left + ": " + error;
    return ReadResult::kSkipped;
  }
  return ReadResult::kFrame;
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& dir, const std::string& layout,
                                               std::string& error) {
  if (!fs::is_directory(dir)) {
    error = dir + ": not a folder";
    return nullptr;
  }
  std::string l = layout;
  if (l.empty()) {
    if (fs::exists(dir + "/camera/frames.csv"))
      l = "legato";
    else if (fs::exists(dir + "/mav0/cam0/data.csv"))
      l = "euroc";
    else if (fs::exists(dir + "/calib.txt") && fs::is_directory(dir + "/image_l"))
      l = "kitti";
    else if (fs::exists(dir + "/rgb.txt") && fs::exists(dir + "/depth.txt"))
      l = "tum";
    else {
      error = dir +
              ": no image sequence recognised (expected camera/frames.csv, mav0/cam0/data.csv, "
              "calib.txt with image_l/, or rgb.txt with depth.txt)";
      return nullptr;
    }
  }
  if (l == "legato") return open_legato_source(dir, error);
  if (l == "euroc") return open_euroc_source(dir, error);
  if (l == "kitti") return open_kitti_source(dir, error);
  if (l == "tum") return open_tum_source(dir, error);
  error = "unknown layout '" + l + "' (legato, euroc, kitti, tum)";
  return nullptr;
}

}  // namespace legato::vo
