#pragma once
// A ground truth read pose by pose and sampled at the estimate's times: a TUM file (t x y z qx
// qy qz qw, seconds) or a CSV with time_ns, x, y, z, qw, qx, qy, qz (legato-sim record's
// ground_truth.csv). Between two truth poses the position is interpolated linearly and the
// orientation by slerp; an exact time match gives the pose as written. Times where the truth has
// a gap longer than max_gap_s, or that lie outside it, have no truth.
#include <memory>
#include <string>
#include <vector>

#include "legato/eval/ddt.hpp"
#include "legato/offline/csv_reader.hpp"
#include "legato/offline/dataset.hpp"

namespace legato::offline {

class TruthStream {
 public:
  /// Throws DatasetError when the file cannot be read or lacks a needed column.
  TruthStream(const std::string& path, RefusalLog& log, double max_gap_s = 0.1);
  ~TruthStream();
  TruthStream(const TruthStream&) = delete;
  TruthStream& operator=(const TruthStream&) = delete;

  /// The truth at t (times asked in increasing order). False when there is none there.
  bool at(TimeNs t, eval::PosePoint& out);
  [[nodiscard]] const StreamStats& stats() const { return stats_; }

 private:
  bool read(eval::PosePoint& out);
  bool read_tum(eval::PosePoint& out);
  bool read_csv(eval::PosePoint& out);

  std::string path_;
  RefusalLog& log_;
  TimeNs max_gap_ns_;
  bool tum_ = false;
  std::unique_ptr<CsvReader> csv_;
  std::FILE* f_ = nullptr;
  char* line_ = nullptr;
  std::size_t capacity_ = 0;
  long line_no_ = 0;
  std::vector<int> col_;
  std::vector<std::string_view> fields_;
  StreamStats stats_;
  eval::PosePoint a_{}, b_{};
  bool have_a_ = false, have_b_ = false, done_ = false;
};

}  // namespace legato::offline
