#pragma once
// Reports of a study: Markdown summary, CSV and JSON data, and one self-contained HTML file
// (inline SVG plots drawn by gnuplot, tables, the inputs, version and citations). The plots are
// the analogues of Figs. 4, 5, 8, 9 and 10 of Iikawa & Katsuragi (2024).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/harness.hpp"
#include "core/output.hpp"

namespace granpen::compare {

struct ReportOptions {
  std::string gnuplot = "gnuplot";  // executable
  bool plots = true;                // false: tables only (the HTML says so)
};

struct ReportFiles {
  std::filesystem::path html, markdown, json, results_csv, coefficients_csv, verdicts_csv;
  std::vector<std::filesystem::path> plots;  // SVG files
};

/// The study as JSON (inputs, coefficients, statistics, run cost, version, citations).
nlohmann::json study_json(const StudyResult& r);
/// The Markdown summary (tables per case and of the coefficients).
std::string markdown_summary(const StudyResult& r);

/// Writes everything into `out_dir` (created if missing), all files or none. Throws
/// ComputeError if gnuplot fails (with its message), FileError if a file cannot be written.
ReportFiles write_reports(const StudyResult& r, const std::filesystem::path& out_dir,
                          const ReportOptions& opt = {});
/// The same, staged in `outputs`: nothing is written until the caller commits them.
ReportFiles write_reports(const StudyResult& r, const std::filesystem::path& out_dir,
                          const ReportOptions& opt, OutputSet& outputs);

/// The citation keys of the models a study report uses.
std::vector<std::string_view> report_citations(const StudyResult& r);

}  // namespace granpen::compare
