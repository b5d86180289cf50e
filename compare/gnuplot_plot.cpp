#include "compare/gnuplot_plot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace granpen::compare {
namespace {

std::string datum(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Quotes a path for the shell (single quotes, embedded quotes escaped).
std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char ch : s) {
    if (ch == '\'') o += "'\\''";
    else o += ch;
  }
  o += '\'';
  return o;
}

}  // namespace

Plot::Plot(std::string file, std::string title, std::string xlabel, std::string ylabel, bool logx,
           bool logy)
    : file_(std::move(file)) {
  head_ << "set title \"" << title << "\"\nset xlabel \"" << xlabel << "\"\nset ylabel \""
        << ylabel << "\"\nset grid\nset key outside right top\n";
  if (logx) head_ << "set logscale x\nset format x '10^{%L}'\n";
  if (logy) head_ << "set logscale y\nset format y '10^{%L}'\n";
}

void Plot::add(const std::vector<std::vector<double>>& cols, const std::string& clause) {
  const std::string name = "$d" + std::to_string(blocks_++);
  data_ << name << " << EOD\n";
  const std::size_t rows = cols.empty() ? 0 : cols.front().size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) data_ << (j ? " " : "") << datum(cols[j][i]);
    data_ << "\n";
  }
  data_ << "EOD\n";
  if (rows == 0) return;  // nothing to draw
  clauses_.push_back(name + " " + clause);
}

std::string Plot::script(const std::string& output) const {
  std::string s = "set encoding utf8\nset terminal svg size 640,440 enhanced font 'sans,11' "
                  "background rgb 'white'\nset output '" + output + "'\n" +
                  head_.str() + data_.str() + "plot ";
  for (std::size_t i = 0; i < clauses_.size(); ++i) s += (i ? ", \\\n     " : "") + clauses_[i];
  return s + "\n";
}

std::string render_svg(const Plot& p, const std::filesystem::path& dir, const std::string& gnuplot,
                       std::vector<std::filesystem::path>& plots, OutputSet& outputs) {
  const std::filesystem::path svg(p.file());
  const auto script = dir / (svg.stem().string() + ".gp");
  outputs.write(script, p.script(svg.string()));
  const auto drawn = outputs.reserve(svg);
  const auto run_script = outputs.scratch(script);
  write_file_atomic(run_script, p.script(drawn.string()));
  const auto log = outputs.scratch(dir / (svg.stem().string() + ".log"));
  const std::string cmd = shell_quote(gnuplot) + " " + shell_quote(run_script.string()) + " > " +
                          shell_quote(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0 || std::filesystem::file_size(drawn, ec) == 0 || ec) {
    std::string msg;
    try { msg = read_text_file(log); } catch (const FileError&) {}
    throw ComputeError("gnuplot failed on " + script.string() + " (exit " + std::to_string(rc) +
                       "): " + msg.substr(0, 400));
  }
  plots.push_back(svg);
  return read_text_file(drawn);
}

}  // namespace granpen::compare
