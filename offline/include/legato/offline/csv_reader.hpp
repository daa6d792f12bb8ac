#pragma once
// One CSV file of a dataset, read row by row (memory flat in the file's length): a header of
// column names, then rows of numbers. Each row is checked as it is read; a bad row is reported
// with "file:line" and the caller decides to skip it.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace legato::offline {

class CsvReader {
 public:
  /// Opens `path` and reads its header (the first line that is not empty or a '#' comment).
  /// Throws std::runtime_error naming the file when it cannot be opened, is not a regular file
  /// or has no header.
  explicit CsvReader(std::string path);
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;
  ~CsvReader();

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }
  /// Index of the column named `name`, or -1.
  [[nodiscard]] int column(std::string_view name) const;
  /// "path:line" of the row read last (of the header before the first row).
  [[nodiscard]] std::string where() const;
  [[nodiscard]] long line() const { return line_; }
  /// Share of the file's bytes read so far, in [0, 1] (for progress).
  [[nodiscard]] double fraction_read() const;

  /// Reads the next data row into fields (views into an internal buffer, valid until the next
  /// call). False at the end of the file. Blank lines and '#' comments are skipped. A row whose
  /// number of fields differs from the header's is returned all the same: check with
  /// fields.size() == header().size().
  bool next(std::vector<std::string_view>& fields);

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::vector<std::string> header_;
  char* buffer_ = nullptr;  // getline(3)'s buffer
  std::size_t capacity_ = 0;
  std::string_view text_;  // the line read last, without its end of line
  long line_ = 0;
  long size_ = 0;
  bool read_line();
};

/// Parses a whole field as a double (decimal or exponent notation; "nan" and "inf" read as
/// such, to be refused by the caller). False on anything else, e.g. an empty field or "1.2x".
bool parse_double(std::string_view field, double& out);
/// Parses a whole field as a signed 64-bit integer. False on anything else or on overflow.
bool parse_int64(std::string_view field, std::int64_t& out);

}  // namespace legato::offline
