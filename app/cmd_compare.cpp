// `granpen compare STUDY.toml`: the comparison harness. Runs (or reuses) the reference forces of
// every case, computes the closed form and slip-line predictions beside them and writes the
// study report (report.html, summary.md, results.csv, coefficients.csv, study.json, series/,
// plots/) into --out-dir. Study format: docs/harness.md.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <omp.h>

#include "app/command.hpp"
#include "app/threads.hpp"
#include "compare/harness.hpp"
#include "compare/report.hpp"
#include "compare/study.hpp"
#include "core/error.hpp"

namespace granpen::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_compare_signal(int) { g_stop.store(true); }

struct CompareOptions {
  std::string study;
  std::string out_dir;
  int threads = 0;
  bool no_plots = false;
  bool quiet = false;
};

int run(const CompareOptions& o) {
  const compare::Study study = compare::load_study(o.study);
  compare::check_study_files(study);  // before the output folder is created
  const int threads = resolve_threads(o.threads);
  const std::filesystem::path out = o.out_dir.empty() ? "compare-" + study.name : o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw FileError("cannot create output folder '" + out.string() + "': " + ec.message());
  compare::HarnessControl ctl;
  ctl.out_dir = out;
  ctl.threads = threads;
  ctl.stop_requested = [] { return g_stop.load(); };
  std::signal(SIGINT, on_compare_signal);
  std::signal(SIGTERM, on_compare_signal);
  if (!o.quiet) {
    ctl.message = [](const std::string& line) { std::cout << line << std::endl; };
    if (isatty(fileno(stderr)))
      ctl.dem_progress = [](const std::string& phase, double done) {
        std::fprintf(stderr, "\r  %s: %5.1f %%   ", phase.c_str(), 100.0 * done);
        std::fflush(stderr);
      };
  }
  if (!o.quiet)  // --quiet: no progress; an error is then the only output
    std::cout << "granpen compare: study '" << study.name << "', " << study.cases.size()
              << " cases -> " << out.string() << "\n";
  const compare::StudyResult result = compare::run_study(study, ctl);
  compare::ReportOptions ropt;
  ropt.plots = !o.no_plots;
  const compare::ReportFiles files = compare::write_reports(result, out, ropt);
  std::cout << "report: " << files.html.string() << "\nsummary: " << files.markdown.string()
            << "\ndata: " << files.results_csv.string() << ", " << files.json.string() << "\n"
            << files.plots.size() << " plots; wall time " << result.wall_seconds << " s\n";
  return kExitOk;
}

const Registration reg{"compare", 50, [](CLI::App& parent) -> Runner {
  auto* sub = parent.add_subcommand(
      "compare", "run a study: DEM or external reference forces beside the closed form and the "
                 "slip-line solution, with the paper's ratios, fits and an HTML report");
  auto o = std::make_shared<CompareOptions>();
  sub->add_option("study", o->study, "study TOML file (docs/harness.md)")->required();
  sub->add_option("--out-dir", o->out_dir, "output folder (default compare-<study name>)");
  sub->add_option("--threads", o->threads, "OpenMP threads of the DEM runs (default: all)");
  sub->add_flag("--no-plots", o->no_plots, "tables only (no gnuplot)");
  sub->add_flag("--quiet", o->quiet, "no progress lines");
  return [o] { return run(*o); };
}};

}  // namespace
}  // namespace granpen::app
