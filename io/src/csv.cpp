#include "rlnav/io/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>

#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"

namespace rlnav {
namespace {

// The UTF-8 byte order mark that spreadsheet exports write at the start of a file.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

std::string_view StripPlus(std::string_view s) {
  // from_chars takes '-' but not '+'; "+-1" must stay invalid.
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

std::string Join(std::span<const std::string_view> names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

// --- CsvReader ---

CsvReader::CsvReader(std::string text, std::string file)
    : text_(std::move(text)), file_(std::move(file)) {
  // A byte order mark is not part of the first column name.
  if (text_.starts_with(kUtf8Bom)) pos_ = kUtf8Bom.size();
}

CsvReader CsvReader::Parse(std::string text, std::string file) {
  CsvReader reader(std::move(text), std::move(file));
  if (!reader.ReadLine()) {
    throw InputError({reader.file_, 1, 0}, "", "expected a header line, got an empty file");
  }
  reader.header_line_ = reader.line_;
  reader.header_ = std::move(reader.fields_);
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < reader.header_.size(); ++i) {
    const std::string& name = reader.header_[i];
    if (name.empty()) {
      reader.FailRow("header: expected a column name in column " + std::to_string(i + 1) +
                     ", got an empty field");
    }
    if (!seen.insert(name).second) {
      reader.FailRow("header: duplicate column " + QuoteExcerpt(name));
    }
  }
  return reader;
}

CsvReader CsvReader::Load(const std::filesystem::path& path) {
  return Parse(ReadTextFile(path, kCsvFileSizeLimit), path.string());
}

bool CsvReader::ReadLine() {
  while (pos_ < text_.size()) {
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string::npos) end = text_.size();
    std::string_view line(text_.data() + pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    line_ = next_line_;
    ++next_line_;
    pos_ = end + 1;
    if (line.empty()) continue;

    fields_.clear();
    std::size_t i = 0;
    while (true) {
      std::string field;
      if (i < line.size() && line[i] == '"') {
        ++i;
        bool closed = false;
        while (i < line.size()) {
          if (line[i] == '"') {
            if (i + 1 < line.size() && line[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            closed = true;
            ++i;
            break;
          }
          field += line[i++];
        }
        if (!closed) {
          FailRow("field " + std::to_string(fields_.size() + 1) +
                  ": expected a closing '\"' before the end of the line");
        }
        if (i < line.size() && line[i] != ',') {
          FailRow("field " + std::to_string(fields_.size() + 1) +
                  ": expected ',' after a quoted field, got " + QuoteExcerpt(line.substr(i, 1)));
        }
      } else {
        const std::size_t comma = line.find(',', i);
        const std::size_t stop = comma == std::string_view::npos ? line.size() : comma;
        field.assign(line.substr(i, stop - i));
        if (field.find('"') != std::string::npos) {
          FailRow("field " + std::to_string(fields_.size() + 1) +
                  ": expected '\"' only around a quoted field, got " + QuoteExcerpt(field));
        }
        i = stop;
      }
      fields_.push_back(std::move(field));
      if (i >= line.size()) break;
      ++i;  // the comma
      if (i == line.size()) {
        fields_.emplace_back();  // a trailing comma ends in an empty field
        break;
      }
    }
    return true;
  }
  return false;
}

int CsvReader::FindColumn(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvReader::RequireColumn(std::string_view name) const {
  const int column = FindColumn(name);
  if (column < 0) {
    std::string header;
    for (const std::string& h : header_) {
      if (!header.empty()) header += ',';
      header += h;
    }
    throw InputError({file_, header_line_, 0}, "",
                     "missing column " + Quote(name) + " (header: " + QuoteExcerpt(header) + ")");
  }
  return column;
}

void CsvReader::CheckColumns(std::span<const std::string_view> allowed) const {
  for (const std::string& name : header_) {
    bool known = false;
    for (std::string_view a : allowed)
      known = known || a == name;
    if (!known) {
      throw InputError({file_, header_line_, 0}, name,
                       "unexpected column (expected: " + Join(allowed) + ")");
    }
  }
}

bool CsvReader::Next() {
  if (!ReadLine()) {
    line_ = next_line_ - 1;
    return false;
  }
  if (fields_.size() != header_.size()) {
    FailRow("expected " + std::to_string(header_.size()) + " fields (one per column), got " +
            std::to_string(fields_.size()));
  }
  return true;
}

const std::string& CsvReader::Field(int column) const {
  if (column < 0 || static_cast<std::size_t>(column) >= fields_.size()) {
    throw std::out_of_range("CsvReader::Field: column " + std::to_string(column) +
                            " out of range for a row of " + std::to_string(fields_.size()));
  }
  return fields_[static_cast<std::size_t>(column)];
}

double CsvReader::Double(int column) const {
  const std::string& field = Field(column);
  const std::string_view text = StripPlus(Trim(field));
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) {
    Fail(column, "expected a number within the range of a double, got " + QuoteExcerpt(field));
  }
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    Fail(column, "expected a number, got " + QuoteExcerpt(field));
  }
  return value;
}

double CsvReader::FiniteDouble(int column) const {
  const double value = Double(column);
  if (!std::isfinite(value))
    Fail(column, "expected a finite number, got " + QuoteExcerpt(Field(column)));
  return value;
}

long CsvReader::Integer(int column) const {
  const std::string& field = Field(column);
  const std::string_view text = StripPlus(Trim(field));
  long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    Fail(column, "expected an integer, got " + QuoteExcerpt(field));
  }
  return value;
}

void CsvReader::Fail(int column, const std::string& detail) const {
  const std::string name = column >= 0 && static_cast<std::size_t>(column) < header_.size()
                               ? header_[static_cast<std::size_t>(column)]
                               : "column " + std::to_string(column + 1);
  throw InputError(Here(), name, detail);
}

void CsvReader::FailRow(const std::string& detail) const {
  throw InputError(Here(), "", detail);
}

// --- output ---

std::string FormatCsvDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return std::string(buffer, static_cast<std::size_t>(n));
}

CsvWriter::CsvWriter(std::span<const std::string> columns) : num_columns_(columns.size()) {
  if (columns.empty()) throw std::invalid_argument("CsvWriter: expected at least one column");
  for (const std::string& c : columns)
    Add(std::string_view(c));
  EndRow();
  num_rows_ = 0;
}

void CsvWriter::BeginField() {
  if (fields_in_row_ > 0) text_ += ',';
  ++fields_in_row_;
}

CsvWriter& CsvWriter::Add(double value) {
  BeginField();
  text_ += FormatCsvDouble(value);
  return *this;
}

CsvWriter& CsvWriter::Add(long value) {
  BeginField();
  text_ += std::to_string(value);
  return *this;
}

CsvWriter& CsvWriter::Add(std::string_view text) {
  if (text.find_first_of("\r\n") != std::string_view::npos) {
    // CsvReader reads one record per line, so a line break could not be read back.
    throw std::invalid_argument("CsvWriter::Add: expected a field without line breaks, got '" +
                                std::string(text) + "'");
  }
  BeginField();
  if (text.find_first_of(",\"") == std::string_view::npos) {
    text_ += text;
    return *this;
  }
  text_ += '"';
  for (char c : text) {
    if (c == '"') text_ += '"';
    text_ += c;
  }
  text_ += '"';
  return *this;
}

void CsvWriter::EndRow() {
  if (fields_in_row_ != num_columns_) {
    throw std::logic_error("CsvWriter::EndRow: expected " + std::to_string(num_columns_) +
                           " fields, got " + std::to_string(fields_in_row_));
  }
  text_ += '\n';
  fields_in_row_ = 0;
  ++num_rows_;
}

void CsvWriter::Save(const std::filesystem::path& path) const {
  if (fields_in_row_ != 0) throw std::logic_error("CsvWriter::Save: a row is not ended");
  WriteFileAtomically(path, text_);
}

}  // namespace rlnav
