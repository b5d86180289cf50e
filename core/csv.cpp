#include "core/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_units.hpp"
#include "core/input_file.hpp"

namespace granpen {
namespace {

std::string_view strip_view(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string strip(const std::string& s) { return std::string(strip_view(s)); }

// Calls f(field, index) for each `sep`-separated field of `s` (stripped); returns the count.
template <class F>
std::size_t for_each_field(std::string_view s, char sep, F&& f) {
  std::size_t j = 0;
  for (std::size_t pos = 0;; ++j) {
    const std::size_t comma = s.find(sep, pos);
    f(strip_view(s.substr(pos, comma == std::string_view::npos ? s.npos : comma - pos)), j);
    if (comma == std::string_view::npos) return j + 1;
    pos = comma + 1;
  }
}

// The separator of a header line: a tab or a semicolon if it has one, else a comma.
char separator_of(std::string_view header) {
  if (header.find('\t') != std::string_view::npos) return '\t';
  if (header.find(';') != std::string_view::npos) return ';';
  return ',';
}

// A header field without the double quotes a spreadsheet puts around it.
std::string_view unquote(std::string_view f) {
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"') return strip_view(f.substr(1, f.size() - 2));
  return f;
}

// A number as a CSV field holds it; with a tab or semicolon separator a decimal comma
// ("1,5") is accepted too. False unless the whole field is a number.
bool field_number(std::string_view f, char sep, double& v) {
  std::string buf;
  if (sep != ',' && f.find(',') != std::string_view::npos && f.find('.') == std::string_view::npos) {
    buf.assign(f);
    for (auto& c : buf)
      if (c == ',') c = '.';
    f = buf;
  }
  const char* b = f.data();
  const char* e = f.data() + f.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  return ec == std::errc{} && ptr == e && b != e;
}

}  // namespace

std::size_t Table::index(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return j;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("column '" + name + "' not found; the table has: " + list);
}

std::string to_csv(const Table& table) {
  std::string out;
  for (std::size_t j = 0; j < table.names.size(); ++j)
    out += (j ? "," : "") + table.names[j];
  out += '\n';
  char buf[32];
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t j = 0; j < table.columns.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.10g", table.columns[j][i]);
      if (j) out += ',';
      out += buf;
    }
    out += '\n';
  }
  return out;
}

void write_csv(const std::filesystem::path& path, const Table& table) {
  write_file_atomic(path, to_csv(table));
}

namespace {

// Builds a Table from CSV lines fed one at a time, keeping only the picked columns.
class CsvBuilder {
 public:
  CsvBuilder(const std::string& source, const ColumnPicker& pick) : source_(source), pick_(pick) {}

  void line(std::string_view raw, std::size_t lineno) {
    const std::string_view s = strip_view(raw);
    if (s.empty() || s.front() == '#') return;
    if (s.find('\0') != std::string_view::npos)
      throw FileError(where(lineno) + "binary data in a CSV file");
    if (!have_header_) {
      // The header is the last line before the first row that starts with a number; lines
      // before it (a title, "Test 3, sample A") are skipped.
      const char sep = separator_of(pending_.empty() ? s : std::string_view(pending_));
      const std::string_view f0 = strip_view(s.substr(0, std::min(s.find(sep), s.size())));
      double first = 0.0;
      if (!field_number(f0, sep, first)) {
        pending_.assign(s);
        return;
      }
      if (pending_.empty())
        throw FileError(where(lineno) + "a row of numbers before any header line; the first "
                        "line must name the columns with their units, e.g. 'depth (mm), force (N)'");
      header(pending_);
    }
    const std::size_t fields = for_each_field(s, sep_, [&](std::string_view f, std::size_t j) {
      if (j >= header_.size()) return;
      const double v = number(f, j, lineno);
      if (slot_[j] != kDropped) table_.columns[slot_[j]].push_back(v);
    });
    if (fields != header_.size())
      throw FileError(where(lineno) + "expected " + std::to_string(header_.size()) +
                      " fields, found " + std::to_string(fields));
  }

  Table finish() {
    if (!have_header_ && !pending_.empty()) header(pending_);
    if (!have_header_) throw FileError(source_ + ": empty CSV file (no header line)");
    return std::move(table_);
  }

 private:
  static constexpr std::size_t kDropped = static_cast<std::size_t>(-1);

  [[nodiscard]] std::string where(std::size_t lineno) const {
    return source_ + ":" + std::to_string(lineno) + ": ";
  }

  void header(std::string_view s) {
    sep_ = separator_of(s);
    for_each_field(s, sep_, [&](std::string_view f, std::size_t) { header_.emplace_back(unquote(f)); });
    std::vector<std::size_t> keep(header_.size());
    for (std::size_t j = 0; j < keep.size(); ++j) keep[j] = j;
    if (pick_) keep = pick_(header_);
    slot_.assign(header_.size(), kDropped);
    for (std::size_t k = 0; k < keep.size(); ++k) {
      if (slot_.at(keep[k]) != kDropped)
        throw InputError(source_ + ": column '" + header_[keep[k]] + "' is chosen twice");
      slot_[keep[k]] = k;
      table_.names.push_back(header_[keep[k]]);
    }
    table_.columns.assign(keep.size(), {});
    have_header_ = true;
  }

  double number(std::string_view f, std::size_t j, std::size_t lineno) const {
    double v = 0.0;
    if (!field_number(f, sep_, v))
      throw FileError(where(lineno) + "field " + std::to_string(j + 1) + " ('" + header_[j] +
                      "') = '" + std::string(f) + "' is not a number");
    if (!std::isfinite(v))
      throw FileError(where(lineno) + "field " + std::to_string(j + 1) + " ('" + header_[j] +
                      "') = '" + std::string(f) + "' is not finite");
    return v;
  }

  const std::string& source_;
  const ColumnPicker& pick_;
  bool have_header_ = false;
  char sep_ = ',';
  std::string pending_;  // the last non-numeric line: the header once a row of numbers follows
  std::vector<std::string> header_;
  std::vector<std::size_t> slot_;  // header column -> column of table_, or kDropped
  Table table_;
};

}  // namespace

namespace {

template <class Lines>
Table read_lines(Lines& lines, const std::string& source, const ColumnPicker& pick) {
  CsvBuilder csv(source, pick);
  for (std::string line; lines.next(line);) csv.line(line, lines.line_number());
  return csv.finish();
}

}  // namespace

Table parse_csv(std::string_view text, const std::string& source, const ColumnPicker& pick) {
  TextLines lines(text);
  return read_lines(lines, source, pick);
}

Table read_csv(const std::filesystem::path& path, const ColumnPicker& pick) {
  LineReader lines(path, kMaxDataInputBytes, "CSV file");
  return read_lines(lines, lines.source(), pick);
}

HeaderField split_header(const std::string& raw) {
  const std::string field = strip(raw);
  // "depth (mm)", "F [N]": the unit in brackets at the end
  if (!field.empty() && (field.back() == ')' || field.back() == ']')) {
    const auto lb = field.rfind(field.back() == ')' ? '(' : '[');
    if (lb != std::string::npos && lb > 0)
      return {strip(field.substr(0, lb)), strip(field.substr(lb + 1, field.size() - lb - 2))};
  }
  // "depth/mm", "stress/kN/m2": the unit after the first slash
  const auto slash = field.find('/');
  if (slash != std::string::npos && slash > 0)
    return {strip(field.substr(0, slash)), strip(field.substr(slash + 1))};
  // "z_p_mm", "F_N": the unit after the last underscore
  const auto us = field.rfind('_');
  if (us == std::string::npos || us == 0) return {field, ""};
  return {field.substr(0, us), field.substr(us + 1)};
}

std::optional<double> column_unit(const std::string& header, const std::string& flag_unit,
                                  Dimension dim, const std::string& flag_name) {
  const HeaderField h = split_header(header);
  std::optional<double> from_header;
  if (!h.unit.empty()) {
    try {
      from_header = unit_factor(h.unit, dim, header);
    } catch (const InputError&) {  // not a unit of this dimension: the header names none
    }
  }
  if (flag_unit.empty()) return from_header;
  const double f = unit_factor(flag_unit, dim, flag_name);
  if (from_header && *from_header != f)
    throw InputError(flag_name + " = " + flag_unit + " contradicts the unit '" + h.unit +
                     "' in the column header '" + header + "'; drop " + flag_name +
                     " (the header's unit is used) or correct the header");
  return f;
}

ColumnUnit take_column_unit(const std::string& header, const std::string& given_unit,
                            Dimension dim, const std::string& option, const std::string& source,
                            const std::string& role) {
  const auto f = column_unit(header, given_unit, dim, source + ": " + option);
  if (!f) {
    const HeaderField h = split_header(header);
    std::string msg = source + ": the " + role + " column '" + header + "' carries no " +
                      std::string(dimension_name(dim)) + " unit";
    if (!h.unit.empty()) msg += " ('" + h.unit + "' is not one)";
    msg += "; write it in the header, e.g. '" + (h.unit.empty() ? h.name : header) + " (" +
           std::string(accepted_units(dim).at(1)) + ")', or give " + option + " (accepted: " +
           unit_list(dim) + ")";
    throw InputError(msg);
  }
  ColumnUnit u;
  u.factor = *f;
  u.from_option = !given_unit.empty();
  u.unit = u.from_option ? given_unit : split_header(header).unit;
  InputUnitLog::instance().record({role + " column", u.from_option ? option : "header of " + source,
                                   header, u.unit, u.factor, std::string(si_unit(dim))});
  return u;
}

}  // namespace granpen
