#include "rlnav/io/training_log.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"

namespace rlnav {
namespace {

constexpr std::size_t kWidth = kTrainingLogColumns.size();

constexpr std::size_t ColumnIndex(std::string_view name) {
  for (std::size_t k = 0; k < kWidth; ++k) {
    if (kTrainingLogColumns[k].name == name) return k;
  }
  return kWidth;
}
constexpr std::size_t kReward = ColumnIndex("reward");
static_assert(kReward < kWidth);

// The field of `row` a column names, as a double (exact for the integer fields' range).
double Get(const TrainingLogRow& row, const TrainingLogColumn& column) {
  return std::visit([&](auto member) { return static_cast<double>(row.*member); }, column.member);
}

}  // namespace

std::string FormatTrainingLogCsv(std::span<const TrainingLogRow> rows) {
  std::vector<std::string> names;
  for (const TrainingLogColumn& c : kTrainingLogColumns)
    names.emplace_back(c.name);
  CsvWriter csv(names);
  for (const TrainingLogRow& row : rows) {
    for (const TrainingLogColumn& c : kTrainingLogColumns) {
      if (const auto* integer = std::get_if<long TrainingLogRow::*>(&c.member)) {
        csv.Add(row.**integer);
      } else if (const double v = row.*std::get<double TrainingLogRow::*>(c.member);
                 std::isnan(v)) {
        csv.Add(std::string_view());
      } else {
        csv.Add(v);
      }
    }
    csv.EndRow();
  }
  return csv.text();
}

void SaveTrainingLogCsv(std::span<const TrainingLogRow> rows, const std::filesystem::path& path) {
  WriteFileAtomically(path, FormatTrainingLogCsv(rows));
}

std::vector<TrainingLogRow> LoadTrainingLogCsv(const std::filesystem::path& path) {
  CsvReader csv = CsvReader::Load(path);
  std::array<int, kWidth> index{};
  for (std::size_t k = 0; k < kWidth; ++k) {
    const TrainingLogColumn& c = kTrainingLogColumns[k];
    index[k] = c.required ? csv.RequireColumn(c.name) : csv.FindColumn(c.name);
  }
  std::vector<TrainingLogRow> rows;
  while (csv.Next()) {
    TrainingLogRow& row = rows.emplace_back();
    for (std::size_t k = 0; k < kWidth; ++k) {
      const TrainingLogColumn& c = kTrainingLogColumns[k];
      const int column = index[k];
      if (const auto* integer = std::get_if<long TrainingLogRow::*>(&c.member)) {
        row.** integer = column < 0 ? 0 : csv.Integer(column);
        continue;
      }
      double& value = row.*std::get<double TrainingLogRow::*>(c.member);
      value = column < 0 || csv.Field(column).empty() ? std::numeric_limits<double>::quiet_NaN()
                                                      : csv.Double(column);
    }
    if (!std::isfinite(row.reward)) {
      csv.Fail(index[kReward],
               "expected a finite number, got " + QuoteExcerpt(csv.Field(index[kReward])));
    }
  }
  if (rows.empty()) csv.FailRow("expected at least one row, got a header and no rows");
  return rows;
}

std::vector<double> FlattenTrainingLog(std::span<const TrainingLogRow> rows) {
  std::vector<double> values;
  values.reserve(rows.size() * kWidth);
  for (const TrainingLogRow& row : rows) {
    for (const TrainingLogColumn& c : kTrainingLogColumns)
      values.push_back(Get(row, c));
  }
  return values;
}

std::vector<TrainingLogRow> UnflattenTrainingLog(std::span<const double> values) {
  if (values.size() % kWidth != 0) {
    throw std::invalid_argument("training log: expected a multiple of " + std::to_string(kWidth) +
                                " values (one row of every column), got " +
                                std::to_string(values.size()));
  }
  std::vector<TrainingLogRow> rows(values.size() / kWidth);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t k = 0; k < kWidth; ++k) {
      const double v = values[r * kWidth + k];
      std::visit(
          [&](auto member) {
            rows[r].*member = static_cast<std::decay_t<decltype(rows[r].*member)>>(v);
          },
          kTrainingLogColumns[k].member);
    }
  }
  return rows;
}

}  // namespace rlnav
