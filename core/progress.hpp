#pragma once
// Progress reports of long runs (DEM, studies, FE, slip-line convergence) on standard error:
// a live one-line display, rewritten in place, on a terminal; plain lines at a steady pace
// (at most one per interval, GRANPEN_PROGRESS_INTERVAL seconds, default 5) when standard error
// is a file or a pipe (batch jobs, notebooks). And the estimate of the time left over many
// runs (`granpen run`, `granpen compare`) from the work done so far.
#include <cstdio>
#include <optional>
#include <string>

namespace granpen {

/// How progress goes to a stream.
struct ProgressStyle {
  bool live = false;      // a terminal: one line rewritten in place ('\r', clear to end of line)
  double interval = 5.0;  // [s] plain lines: at least this long between two lines
};

inline constexpr double kDefaultProgressInterval = 5.0;  // [s]
inline constexpr const char* kProgressIntervalVariable = "GRANPEN_PROGRESS_INTERVAL";

/// The style for `stream`: live when it is a terminal; the interval of plain lines from the
/// environment variable GRANPEN_PROGRESS_INTERVAL (seconds: "2", "0.5 s"; default 5 s; a value
/// that is not a non-negative number gives a warning on the stream and the default).
ProgressStyle progress_style(std::FILE* stream);

/// Parses a GRANPEN_PROGRESS_INTERVAL value: a non-negative number of seconds, with an
/// optional unit "s". Returns nothing when it is not one.
std::optional<double> parse_progress_interval(const std::string& text);

/// One progress display. show() is called as often as the run likes; what reaches the stream
/// is throttled: a live line at most about 10 times a second, a plain line at most once per
/// style.interval (the first call, and calls with `force`, always print).
class ProgressLine {
 public:
  ProgressLine(std::FILE* stream, ProgressStyle style, std::string prefix = {});
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine();

  void show(const std::string& text, bool force = false);
  /// Ends a live line with a newline (nothing for plain lines); the next show() starts afresh.
  void finish();
  [[nodiscard]] const ProgressStyle& style() const { return style_; }

 private:
  std::FILE* stream_;
  ProgressStyle style_;
  std::string prefix_;
  double last_ = -1.0;  // [s] since t0_ of the last line printed; < 0: none yet
  bool open_ = false;   // a live line is on the terminal
  double t0_;
};

/// "12 s", "3 min 05 s", "2 h 10 min".
std::string format_duration(double seconds);

/// The time left over a fixed amount of work (e.g. the penetration steps of every DEM run of a
/// study), from the rate of the work done so far in this session. Work done before the
/// session (a reused run, the part of a resumed run done earlier) is credited with skip(): it
/// counts as done but not in the rate.
class EtaEstimator {
 public:
  explicit EtaEstimator(double total_work = 0.0) : total_(total_work) {}
  void add_work(double work) { total_ += work; }
  /// Work that takes no time in this session.
  void skip(double work) { skipped_ += work; }
  /// Work done in this session so far (from its start), and the seconds it has taken.
  void update(double done_work, double elapsed_seconds) {
    done_ = done_work;
    elapsed_ = elapsed_seconds;
  }
  [[nodiscard]] double total() const { return total_; }
  [[nodiscard]] double done() const { return done_ + skipped_; }
  /// Fraction of all the work done, in [0, 1].
  [[nodiscard]] double fraction() const;
  /// Seconds left at the session's rate; none until some work was done in measurable time.
  [[nodiscard]] std::optional<double> eta_seconds() const;

 private:
  double total_ = 0.0, skipped_ = 0.0, done_ = 0.0, elapsed_ = 0.0;
};

}  // namespace granpen
