#pragma once
// The display of a study's DEM runs for `granpen run` and `granpen compare`: the harness's
// messages on standard output, the running DEM run's progress on standard error (a live line on
// a terminal, plain lines at a steady pace otherwise, core/progress.hpp), each with the share of
// all the study's penetration steps done and the time left for them.
#include <memory>
#include <string>

#include "compare/harness.hpp"
#include "core/progress.hpp"

namespace granpen::app {

/// "angular_t30_C0 penetrate: 45.2 % (...) | DEM run 2 of 4, all runs 37.5 %, ETA 3 min 10 s".
std::string study_progress_text(const compare::StudyProgress& p);

class StudyDisplay {
 public:
  /// `command` prefixes plain lines ("granpen run"); `quiet`: no messages, no progress.
  StudyDisplay(compare::HarnessControl& ctl, const std::string& command, bool quiet);
  /// Ends a live line (before the command's own output).
  void finish() const {
    if (line_) line_->finish();
  }

 private:
  std::shared_ptr<ProgressLine> line_;
};

}  // namespace granpen::app
