#include "legato/offline/csv_reader.hpp"

#include <fast_float/fast_float.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace legato::offline {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  const char* p = line.data();
  const char* const end = p + line.size();
  const char* field = p;
  // A plain loop: fields are some 20 characters, too short for memchr's set-up to pay.
  for (;; ++p) {
    if (p == end || *p == ',') {
      std::string_view f(field, static_cast<std::size_t>(p - field));
      if (!f.empty() && (f.front() == ' ' || f.front() == '\t' || f.back() == ' ' ||
                         f.back() == '\t' || f.back() == '\r'))
        f = trim(f);
      out.push_back(f);
      if (p == end) break;
      field = p + 1;
    }
  }
}

bool skippable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)), buffer_(1u << 20) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw DatasetError(path_ + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw DatasetError(path_ + ": not a regular file");
  }
  size_ = static_cast<long>(st.st_size);
  while (read_line()) {
    if (skippable(text_)) continue;
    std::vector<std::string_view> names;
    split(text_, names);
    for (std::string_view n : names) header_.emplace_back(n);
    return;
  }
  ::close(fd_);
  fd_ = -1;
  throw DatasetError(path_ + ": empty (no header line)");
}

CsvReader::~CsvReader() {
  if (fd_ >= 0) ::close(fd_);
}

int CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

double CsvReader::fraction_read() const {
  if (size_ <= 0) return 1.0;
  return static_cast<double>(consumed_) / static_cast<double>(size_);
}

std::string CsvReader::where() const { return path_ + ":" + std::to_string(line_); }

bool CsvReader::fill() {
  // Keep the unread bytes, move them to the front, read more behind them.
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);  // a line longer than it
  while (true) {
    const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw DatasetError(path_ + ": read error: " + std::strerror(errno));
    if (n == 0) {
      eof_ = true;
      return false;
    }
    end_ += static_cast<std::size_t>(n);
    return true;
  }
}

bool CsvReader::read_line() {
  while (true) {
    const char* start = buffer_.data() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    if (nl != nullptr || (eof_ && end_ > begin_)) {
      const auto len =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - start) : end_ - begin_;
      text_ = std::string_view(start, len);
      const std::size_t used = len + (nl ? 1 : 0);
      begin_ += used;
      consumed_ += static_cast<long>(used);
      ++line_;
      return true;
    }
    if (eof_) return false;
    fill();
  }
}

bool CsvReader::next(std::vector<std::string_view>& fields) {
  while (read_line()) {
    if (skippable(text_)) continue;
    split(text_, fields);
    return true;
  }
  return false;
}

bool CsvReader::next_numbers(int whole_column, std::int64_t& whole, std::vector<double>& values,
                             bool& ok) {
  const std::size_t n = header_.size();
  values.resize(n);
  while (read_line()) {
    if (skippable(text_)) continue;
    const char* p = text_.data();
    const char* const end = p + text_.size();
    ok = false;
    for (std::size_t i = 0; i < n; ++i) {
      while (p != end && (*p == ' ' || *p == '\t')) ++p;
      if (p != end && *p == '+') ++p;
      if (static_cast<int>(i) == whole_column) {
        const std::from_chars_result r = std::from_chars(p, end, whole);
        if (r.ec != std::errc()) return true;
        p = r.ptr;
      } else {
        const fast_float::from_chars_result r = fast_float::from_chars(p, end, values[i]);
        if (r.ec != std::errc()) return true;
        // Beyond the double range is a malformed number (as parse_double says).
        if (!std::isfinite(values[i]) &&
            std::string_view(p, static_cast<std::size_t>(r.ptr - p)).find_first_of("nN") ==
                std::string_view::npos)
          return true;
        p = r.ptr;
      }
      while (p != end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (i + 1 < n) {
        if (p == end || *p != ',') return true;
        ++p;
      }
    }
    ok = p == end;
    return true;
  }
  return false;
}

void CsvReader::split_last(std::vector<std::string_view>& fields) const { split(text_, fields); }

bool parse_double(std::string_view field, double& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  // fast_float (Debian's libfast-float-dev): correctly rounded as strtod, so the shortest text of
  // a double reads back to the same bits, and several times faster than libstdc++ 12's
  // from_chars (a 1 kHz joint log is 36 numbers a row).
  const fast_float::from_chars_result r = fast_float::from_chars(field.data(), end, out);
  if (r.ec != std::errc() || r.ptr != end) return false;
  // Beyond the double range is a malformed number; only "nan" and "inf" read as non-finite.
  return std::isfinite(out) || field.find_first_of("nN") != std::string_view::npos;
}

bool parse_int64(std::string_view field, std::int64_t& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  const auto r = std::from_chars(field.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace legato::offline
