#include "legato/offline/truth_stream.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace legato::offline {
namespace {

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

/// "S.fffffffff" (at most nine decimals) as nanoseconds, exactly: a UNIX time in seconds has
/// more digits than a double keeps. False for any other form (exponents, more decimals).
bool exact_seconds_to_ns(std::string_view s, TimeNs& out) {
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  std::int64_t sec = 0;
  if (whole.empty() || whole.front() == '-' || !parse_int64(whole, sec) || sec > 9'000'000'000LL)
    return false;
  std::int64_t frac = 0;
  if (dot != std::string_view::npos) {
    const std::string_view f = s.substr(dot + 1);
    if (f.empty() || f.size() > 9) return false;
    for (const char c : f) {
      if (c < '0' || c > '9') return false;
      frac = frac * 10 + (c - '0');
    }
    for (std::size_t i = f.size(); i < 9; ++i) frac *= 10;
  }
  out = sec * 1'000'000'000LL + frac;
  return true;
}

bool good_pose(const eval::PosePoint& p) {
  return p.position.allFinite() && p.orientation.coeffs().allFinite() &&
         std::abs(p.orientation.norm() - 1.0) < 1e-3;
}

}  // namespace

TruthStream::TruthStream(const std::string& path, RefusalLog& log, double max_gap_s)
    : path_(path), log_(log), max_gap_ns_(static_cast<TimeNs>(max_gap_s * 1e9)) {
  tum_ = !ends_with(path, ".csv");
  if (tum_) {
    f_ = std::fopen(path.c_str(), "rb");
    if (f_ == nullptr) throw DatasetError(path + ": cannot open: " + std::strerror(errno));
    return;
  }
  csv_ = std::make_unique<CsvReader>(path);
  for (const char* n : {"time_ns", "x", "y", "z", "qw", "qx", "qy", "qz"}) {
    const int c = csv_->column(n);
    if (c < 0)
      throw DatasetError(
          path + ":1: no column '" + n +
          "' (a truth CSV has time_ns, x, y, z, qw, qx, qy, qz; or give a TUM file)");
    col_.push_back(c);
  }
}

TruthStream::~TruthStream() {
  if (f_ != nullptr) std::fclose(f_);
  std::free(line_);
}

bool TruthStream::read_tum(eval::PosePoint& out) {
  ssize_t n = 0;
  while ((n = ::getline(&line_, &capacity_, f_)) >= 0) {
    ++line_no_;
    std::string_view s(line_, static_cast<std::size_t>(n));
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
    std::size_t first = s.find_first_not_of(" \t");
    if (first == s.npos || s[first] == '#') continue;
    ++stats_.rows;
    fields_.clear();
    while (first != s.npos) {
      const std::size_t end = s.find_first_of(" \t,", first);
      fields_.push_back(s.substr(first, end == s.npos ? s.npos : end - first));
      first = end == s.npos ? end : s.find_first_not_of(" \t,", end);
    }
    double v[8];
    bool ok = fields_.size() == 8;
    for (std::size_t i = 0; ok && i < 8; ++i) ok = parse_double(fields_[i], v[i]);
    TimeNs t_ns = 0;
    if (ok && !exact_seconds_to_ns(fields_[0], t_ns)) t_ns = std::llround(v[0] * 1e9);
    if (!ok) {
      log_.add(log_.malformed, path_ + ":" + std::to_string(line_no_) +
                                   ": a TUM row is 't x y z qx qy qz qw'; row refused");
      continue;
    }
    out.time_ns = t_ns;
    out.position = Vec3(v[1], v[2], v[3]);
    out.orientation = Quat(v[7], v[4], v[5], v[6]);
    return true;
  }
  return false;
}

bool TruthStream::read_csv(eval::PosePoint& out) {
  while (csv_->next(fields_)) {
    ++stats_.rows;
    double v[7];
    bool ok = fields_.size() == csv_->header().size() &&
              parse_int64(fields_[static_cast<std::size_t>(col_[0])], out.time_ns);
    for (std::size_t i = 0; ok && i < 7; ++i)
      ok = parse_double(fields_[static_cast<std::size_t>(col_[i + 1])], v[i]);
    if (!ok) {
      log_.add(log_.malformed, csv_->where() + ": not a truth row; refused");
      continue;
    }
    out.position = Vec3(v[0], v[1], v[2]);
    out.orientation = Quat(v[3], v[4], v[5], v[6]);
    return true;
  }
  return false;
}

bool TruthStream::read(eval::PosePoint& out) {
  while (tum_ ? read_tum(out) : read_csv(out)) {
    const std::string where = tum_ ? path_ + ":" + std::to_string(line_no_) : csv_->where();
    if (!good_pose(out)) {
      log_.add(log_.non_finite, where + ": a NaN, infinite or non-unit truth pose; refused");
      continue;
    }
    const eval::PosePoint* last = have_b_ ? &b_ : have_a_ ? &a_ : nullptr;
    if (last && out.time_ns <= last->time_ns) {
      log_.add(log_.time_not_increasing, where + ": truth time not after the previous; refused");
      continue;
    }
    out.orientation.normalize();
    ++stats_.used;
    return true;
  }
  return false;
}

bool TruthStream::at(TimeNs t, eval::PosePoint& out) {
  // Keep a <= t < b, reading ahead as needed.
  while (!done_ && (!have_b_ || b_.time_ns <= t)) {
    if (have_b_) {
      a_ = b_;
      have_a_ = true;
      have_b_ = false;
    }
    eval::PosePoint p;
    if (!read(p)) {
      done_ = true;
      break;
    }
    if (!have_a_) {
      a_ = p;
      have_a_ = true;
    } else {
      b_ = p;
      have_b_ = true;
    }
  }
  if (have_a_ && a_.time_ns == t) {
    out = a_;
    return true;
  }
  if (!have_a_ || !have_b_ || t < a_.time_ns || t > b_.time_ns) return false;
  if (b_.time_ns - a_.time_ns > max_gap_ns_) return false;
  const double s =
      static_cast<double>(t - a_.time_ns) / static_cast<double>(b_.time_ns - a_.time_ns);
  out.time_ns = t;
  out.position = a_.position + s * (b_.position - a_.position);
  out.orientation = a_.orientation.slerp(s, b_.orientation).normalized();
  return true;
}

}  // namespace legato::offline
