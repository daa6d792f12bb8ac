#include "legato/offline/csv_reader.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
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
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

bool skippable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0)
    throw std::runtime_error(path_ + ": cannot open: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(path_ + ": not a regular file");
  size_ = static_cast<long>(st.st_size);
  f_ = std::fopen(path_.c_str(), "rb");
  if (f_ == nullptr) throw std::runtime_error(path_ + ": cannot open: " + std::strerror(errno));
  while (read_line()) {
    if (skippable(text_)) continue;
    std::vector<std::string_view> names;
    split(text_, names);
    for (std::string_view n : names) header_.emplace_back(n);
    return;
  }
  std::fclose(f_);
  f_ = nullptr;
  std::free(buffer_);
  buffer_ = nullptr;
  throw std::runtime_error(path_ + ": empty (no header line)");
}

CsvReader::~CsvReader() {
  if (f_ != nullptr) std::fclose(f_);
  std::free(buffer_);
}

int CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

double CsvReader::fraction_read() const {
  if (f_ == nullptr || size_ <= 0) return 1.0;
  const long pos = std::ftell(f_);
  return pos < 0 ? 0.0 : static_cast<double>(pos) / static_cast<double>(size_);
}

std::string CsvReader::where() const { return path_ + ":" + std::to_string(line_); }

bool CsvReader::read_line() {
  const ssize_t n = ::getline(&buffer_, &capacity_, f_);
  if (n < 0) return false;
  std::size_t len = static_cast<std::size_t>(n);
  if (len > 0 && buffer_[len - 1] == '\n') --len;
  text_ = std::string_view(buffer_, len);
  ++line_;
  return true;
}

bool CsvReader::next(std::vector<std::string_view>& fields) {
  while (read_line()) {
    if (skippable(text_)) continue;
    split(text_, fields);
    return true;
  }
  return false;
}

bool parse_double(std::string_view field, double& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  const auto r = std::from_chars(field.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

bool parse_int64(std::string_view field, std::int64_t& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  const auto r = std::from_chars(field.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace legato::offline
