#include "app/study_progress.hpp"

#include <cstdio>
#include <iostream>

namespace granpen::app {

std::string study_progress_text(const compare::StudyProgress& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, " | DEM run %zu of %zu, all runs %.1f %%, ETA ", p.run, p.runs,
                100.0 * p.overall);
  return p.label + " " + p.run_text + buf +
         (p.eta_seconds ? format_duration(*p.eta_seconds) : std::string("after the first penetration report"));
}

StudyDisplay::StudyDisplay(compare::HarnessControl& ctl, const std::string& command, bool quiet) {
  if (quiet) return;
  const ProgressStyle style = progress_style(stderr);
  line_ = std::make_shared<ProgressLine>(stderr, style, style.live ? "  " : command + ": ");
  if (!style.live && style.interval < 1.0) ctl.progress_every = style.interval;
  ctl.message = [line = line_](const std::string& text) {
    line->finish();
    std::cout << text << std::endl;
  };
  ctl.dem_progress = [line = line_](const compare::StudyProgress& p) { line->show(study_progress_text(p)); };
}

}  // namespace granpen::app
