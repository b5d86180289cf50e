#include "core/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace granpen {
namespace {

std::string strip(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, ',')) out.push_back(strip(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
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

Table parse_csv(const std::string& text, const std::string& source) {
  Table table;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = strip(line);
    if (s.empty() || s.front() == '#') continue;
    if (s.find('\0') != std::string::npos)
      throw FileError(source + ":" + std::to_string(lineno) + ": binary data in a CSV file");
    auto fields = split_fields(s);
    if (!have_header) {
      table.names = fields;
      table.columns.assign(fields.size(), {});
      have_header = true;
      continue;
    }
    if (fields.size() != table.names.size())
      throw FileError(source + ":" + std::to_string(lineno) + ": expected " +
                      std::to_string(table.names.size()) + " fields, found " +
                      std::to_string(fields.size()));
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string& f = fields[j];
      double v = 0.0;
      const char* b = f.data();
      const char* e = f.data() + f.size();
      if (b != e && *b == '+') ++b;
      auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec != std::errc{} || ptr != e || b == e)
        throw FileError(source + ":" + std::to_string(lineno) + ": field " + std::to_string(j + 1) +
                        " ('" + table.names[j] + "') = '" + f + "' is not a number");
      if (!std::isfinite(v))
        throw FileError(source + ":" + std::to_string(lineno) + ": field " + std::to_string(j + 1) +
                        " ('" + table.names[j] + "') = '" + f + "' is not finite");
      table.columns[j].push_back(v);
    }
  }
  if (!have_header) throw FileError(source + ": empty CSV file (no header line)");
  return table;
}

Table read_csv(const std::filesystem::path& path) {
  return parse_csv(read_text_file(path), path.string());
}

HeaderField split_header(const std::string& field) {
  const auto lb = field.find('[');
  if (lb != std::string::npos) {
    const auto rb = field.find(']', lb);
    return {strip(field.substr(0, lb)), strip(field.substr(lb + 1, rb == std::string::npos
                                                                        ? std::string::npos
                                                                        : rb - lb - 1))};
  }
  const auto us = field.rfind('_');
  if (us == std::string::npos) return {field, ""};
  return {field.substr(0, us), field.substr(us + 1)};
}

}  // namespace granpen
