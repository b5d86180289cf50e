#include "compare/report_table.hpp"

#include <stdexcept>

namespace granpen::compare {

void ReportTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != header.size())
    throw std::logic_error("report table: a row of " + std::to_string(cells.size()) +
                           " cells for " + std::to_string(header.size()) + " columns");
  rows.push_back(std::move(cells));
}

namespace {

std::string markdown_cell(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '|') o += "\\|";
    else if (ch == '\n' || ch == '\r') o += ' ';
    else o += ch;
  }
  return o;
}

void markdown_row(std::string& out, const std::vector<std::string>& cells) {
  out += "|";
  for (const auto& c : cells) {
    out += ' ';
    out += markdown_cell(c);
    out += " |";
  }
  out += "\n";
}

void html_row(std::string& out, const std::vector<std::string>& cells, const char* tag) {
  out += "<tr>";
  for (const auto& c : cells) {
    out.append("<").append(tag).append(">");
    out += html_escape(c);
    out.append("</").append(tag).append(">");
  }
  out += "</tr>\n";
}

std::string csv_cell(const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"') o += '"';
    o += ch;
  }
  o += '"';
  return o;
}

void csv_row(std::string& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    out += csv_cell(cells[i]);
  }
  out += "\n";
}

}  // namespace

std::string to_markdown(const ReportTable& table) {
  std::string out;
  markdown_row(out, table.header);
  out += "|";
  for (std::size_t i = 0; i < table.header.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& r : table.rows) markdown_row(out, r);
  return out;
}

std::string to_html(const ReportTable& table) {
  std::string out = "<table>\n";
  html_row(out, table.header, "th");
  for (const auto& r : table.rows) html_row(out, r, "td");
  return out + "</table>\n";
}

std::string to_csv(const ReportTable& table) {
  std::string out;
  csv_row(out, table.header);
  for (const auto& r : table.rows) csv_row(out, r);
  return out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += ch;
    }
  }
  return o;
}

}  // namespace granpen::compare
