#pragma once
// Reads a results.csv (results_table.h) back into a plain numeric table: the column
// names of the header and one row of doubles per sample, each row remembering its
// line in the file so that later checks can name it.
//
// Format accepted: one header line of comma-separated column names, then one line
// per row with exactly as many comma-separated numbers. Blank lines and lines
// starting with '#' are skipped. Every cell must be a complete number (strtod
// syntax, surrounding spaces allowed; "nan" and "inf" are read as such and left to
// the consumer to reject).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace kneesim {

/// Column names and rows of numbers, in the units of the column names.
struct ResultsTable {
  std::string source;                     ///< file the table came from (for messages)
  std::vector<std::string> columns;       ///< header names, in file order
  std::vector<std::vector<double>> rows;  ///< rows[i].size() == columns.size()
  std::vector<int> line_numbers;          ///< 1-based file line of rows[i]

  /// Index of `name` in `columns`. Throws InputError(source, "header", ...) naming
  /// the missing column when there is none.
  std::size_t FindColumn(const std::string& name) const;
  /// "line N" of row `row`, for error locations.
  std::string DescribeRow(std::size_t row) const;
};

/// Reads `path`. Throws InputError naming the file and, where it applies, the line
/// and the column: the file cannot be opened, has no header, repeats a column name,
/// has an empty column name, has a row with the wrong number of fields, or a cell
/// that is not a number (the text is quoted).
ResultsTable ReadResultsCsv(const std::filesystem::path& path);

}  // namespace kneesim
