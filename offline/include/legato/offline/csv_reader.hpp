#pragma once
// One CSV file of a dataset, read row by row (memory flat in the file's length): a header of
// column names, then rows of numbers. Each row is checked as it is read; a bad row is reported
// with "file:line" and the caller decides to skip it.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace legato::offline {

/// A dataset that cannot be read; what() names the file (and line) and says why.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvReader {
 public:
  /// Opens `path` and reads its header (the first line that is not empty or a '#' comment).
  /// Throws DatasetError naming the file when it cannot be opened, is not a regular file or has
  /// no header (and on a read error later).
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

  /// The fast path of a row of numbers: reads the next data row and parses every field in one
  /// pass, field `whole_column` as a whole number into `whole` and every other one as a double
  /// into values[i] (values is resized to the header's width). False at the end of the file;
  /// `ok` false when the row is not that (a field that is no number, another width): then
  /// split_last() gives its fields for the caller's diagnosis.
  bool next_numbers(int whole_column, std::int64_t& whole, std::vector<double>& values, bool& ok);
  /// The fields of the row read last (for a row next_numbers() could not take).
  void split_last(std::vector<std::string_view>& fields) const;

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<std::string> header_;
  // The file is read in large blocks and its lines found in place (no copy per line): a 1 kHz
  // joint log is 40 MB a minute. A line longer than the buffer grows it.
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // the unread bytes: buffer_[begin_, end_)
  bool eof_ = false;
  std::string_view text_;  // the line read last, without its end of line
  long line_ = 0;
  long size_ = 0;
  long consumed_ = 0;  // bytes of the file before buffer_[begin_]
  bool read_line();
  bool fill();
};

/// Parses a whole field as a double (decimal or exponent notation; "nan" and "inf" read as
/// such, to be refused by the caller). False on anything else, e.g. an empty field or "1.2x".
bool parse_double(std::string_view field, double& out);
/// Parses a whole field as a signed 64-bit integer. False on anything else or on overflow.
bool parse_int64(std::string_view field, std::int64_t& out);

}  // namespace legato::offline
