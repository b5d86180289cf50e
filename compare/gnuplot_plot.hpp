#pragma once
// The report's plots: a gnuplot script that writes one SVG, with its data inline as datablocks
// so that the script alone reproduces the plot, and the call of gnuplot that draws it.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/output.hpp"

namespace granpen::compare {

class Plot {
 public:
  Plot(std::string file, std::string title, std::string xlabel, std::string ylabel, bool logx,
       bool logy);
  /// Adds a datablock of columns and a plot clause using it (no clause for an empty block).
  void add(const std::vector<std::vector<double>>& cols, const std::string& clause);
  /// Adds one line of gnuplot settings before the data.
  void set(const std::string& line) { head_ << line << "\n"; }
  [[nodiscard]] bool empty() const { return clauses_.empty(); }
  /// The gnuplot script drawing into `output` (the file of the plot, or a temporary for it).
  [[nodiscard]] std::string script(const std::string& output) const;
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::ostringstream head_, data_;
  std::vector<std::string> clauses_;
  int blocks_ = 0;
};

/// Writes the plot's script into `dir` (as `<stem>.gp`) and the SVG drawn by running `gnuplot`
/// on it (as `p.file()`), both through `outputs`; appends the SVG's path to `plots` and returns
/// its text. Throws ComputeError with gnuplot's messages if it fails.
std::string render_svg(const Plot& p, const std::filesystem::path& dir, const std::string& gnuplot,
                       std::vector<std::filesystem::path>& plots, OutputSet& outputs);

}  // namespace granpen::compare
