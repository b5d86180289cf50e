#pragma once
// The report's tables as data: a header and rows of text cells, built once and rendered to
// Markdown (summary.md), HTML (report.html) and CSV (results.csv, coefficients.csv,
// verdicts.csv). A cell holds text as written; each renderer escapes what its format needs.
#include <string>
#include <vector>

namespace granpen::compare {

struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  explicit ReportTable(std::vector<std::string> columns) : header(std::move(columns)) {}
  /// Appends a row; throws std::logic_error if it has not one cell per column.
  void add_row(std::vector<std::string> cells);
};

/// A Markdown table: header, `|---|` rule, rows; a `|` inside a cell is written `\|`, a line
/// break as a space.
std::string to_markdown(const ReportTable& table);

/// An HTML <table> with a <th> header row; cells HTML-escaped.
std::string to_html(const ReportTable& table);

/// CSV (RFC 4180): a cell is quoted when it holds a comma, a double quote, a line break or
/// leading/trailing space, and a quote inside it doubled.
std::string to_csv(const ReportTable& table);

/// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& s);

}  // namespace granpen::compare
