// Strict CSV input and round-trip CSV output for action files, trajectories, datasets and episode
// records. The dialect is RFC 4180 without line breaks inside fields: one header line of unique
// column names, comma separators, fields optionally double-quoted ("" is a quote inside quotes),
// LF or CRLF line ends; blank lines are skipped. Every error is an InputError naming the file, the
// line and the column ("actions.csv:7: a_torque: expected a finite number, got 'nan'").
#pragma once

#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"

namespace rlnav {

/// The most a CSV file that CsvReader::Load reads may have: 1 GiB. The largest file a valid run
/// writes is an episode record's obstacles.csv of the longest episode (kMaxEpisodeSteps = 100,000
/// steps) with the most obstacles (100), about 0.75 GB at ~75 bytes a row; a training log of
/// 1,000,000 episodes is ~150 MB. The reader holds the whole text, and the parsed rows take about
/// as much again.
inline constexpr FileSizeLimit kCsvFileSizeLimit{std::uintmax_t{1} << 30, "a CSV file"};

/// Reads a CSV text row by row:
///
///   CsvReader csv = CsvReader::Load("actions.csv");
///   const int force = csv.RequireColumn("a_force");
///   while (csv.Next()) use(csv.FiniteDouble(force));
class CsvReader {
 public:
  /// Reads the header of `text`; `file` names it in messages. Throws InputError if the text is
  /// empty, the header is malformed or has an empty or duplicate column name.
  static CsvReader Parse(std::string text, std::string file);
  /// Reads the file at `path` (named as given). Throws InputError if it cannot be read, is not a
  /// regular file or is larger than kCsvFileSizeLimit (ReadTextFile), and as Parse.
  static CsvReader Load(const std::filesystem::path& path);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  /// Index of column `name`, or -1 if the header has none.
  int FindColumn(std::string_view name) const;
  /// Index of column `name`; throws "<file>:<header line>: missing column 'name' (header: a,b)".
  int RequireColumn(std::string_view name) const;
  /// Throws "<file>:<header line>: <name>: unexpected column (expected: a, b)" for the first
  /// header column not in `allowed`.
  void CheckColumns(std::span<const std::string_view> allowed) const;
  void CheckColumns(std::initializer_list<std::string_view> allowed) const {
    CheckColumns(std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }

  /// Advances to the next data row and returns true, or returns false at the end of the text.
  /// Throws InputError if the row does not have one field per column or is badly quoted.
  bool Next();
  /// 1-based line of the current row (of the header before the first Next()).
  int line() const { return line_; }
  /// Field `column` of the current row, unquoted.
  const std::string& Field(int column) const;
  /// Field `column` as a number: decimal or exponent notation, or inf, -inf, nan (any case).
  /// Spaces around the number are ignored. Throws "expected a number, got '<field>'".
  double Double(int column) const;
  /// As Double, and throws "expected a finite number, got '<field>'" for inf and nan.
  double FiniteDouble(int column) const;
  /// Field `column` as a decimal integer; throws "expected an integer, got '<field>'".
  long Integer(int column) const;

  /// Throws InputError "<file>:<line>: <column name>: <detail>" for the current row.
  [[noreturn]] void Fail(int column, const std::string& detail) const;
  /// Throws InputError "<file>:<line>: <detail>" for the current row.
  [[noreturn]] void FailRow(const std::string& detail) const;

 private:
  CsvReader(std::string text, std::string file);
  // Reads the next non-blank line into fields_; false at the end.
  bool ReadLine();
  SourceLocation Here() const { return {file_, line_, 0}; }

  std::string text_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 0;       // line of the current row
  int next_line_ = 1;  // line at pos_
  int header_line_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
};

/// Formats a double so that parsing it gives the same value: printf's %.17g, with infinities and
/// NaN as inf, -inf and nan.
std::string FormatCsvDouble(double value);

/// Builds a CSV text with a fixed header, one row at a time, then writes it atomically.
class CsvWriter {
 public:
  /// Writes the header line. Throws std::invalid_argument if `columns` is empty.
  explicit CsvWriter(std::span<const std::string> columns);
  explicit CsvWriter(std::initializer_list<std::string> columns)
      : CsvWriter(std::span<const std::string>(columns.begin(), columns.size())) {}

  /// Appends one field to the current row.
  CsvWriter& Add(double value);  ///< as FormatCsvDouble
  CsvWriter& Add(long value);
  CsvWriter& Add(int value) { return Add(static_cast<long>(value)); }
  /// Quoted if it contains , or ". Throws std::invalid_argument if it contains a line break.
  CsvWriter& Add(std::string_view text);
  /// Ends the row. Throws std::logic_error unless it has exactly one field per column.
  void EndRow();

  std::size_t num_columns() const { return num_columns_; }
  std::size_t num_rows() const { return num_rows_; }
  /// The text so far (header and completed rows, each ending in '\n').
  const std::string& text() const { return text_; }
  /// Writes text() to `path` with WriteFileAtomically. Throws std::logic_error if a row is open.
  void Save(const std::filesystem::path& path) const;

 private:
  void BeginField();

  std::string text_;
  std::size_t num_columns_ = 0;
  std::size_t num_rows_ = 0;
  std::size_t fields_in_row_ = 0;
};

}  // namespace rlnav
