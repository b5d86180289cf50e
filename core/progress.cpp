#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace granpen {
namespace {

constexpr double kLiveEvery = 0.1;  // [s] between two redraws of a live line

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::optional<double> parse_progress_interval(const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !std::isfinite(v) || v < 0.0) return std::nullopt;
  while (*end == ' ') ++end;
  if (*end == 's') ++end;
  while (*end == ' ') ++end;
  if (*end != '\0') return std::nullopt;
  return v;
}

ProgressStyle progress_style(std::FILE* stream) {
  ProgressStyle st;
  st.live = ::isatty(::fileno(stream)) != 0;
  st.interval = kDefaultProgressInterval;
  if (const char* env = std::getenv(kProgressIntervalVariable); env && *env) {
    if (const auto v = parse_progress_interval(env))
      st.interval = *v;
    else
      std::fprintf(stream, "granpen: warning: %s = '%s' is not a number of seconds (e.g. 2 or 0.5 s); "
                   "progress lines every %g s\n", kProgressIntervalVariable, env, kDefaultProgressInterval);
  }
  return st;
}

ProgressLine::ProgressLine(std::FILE* stream, ProgressStyle style, std::string prefix)
    : stream_(stream), style_(style), prefix_(std::move(prefix)), t0_(now_seconds()) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::show(const std::string& text, bool force) {
  const double t = now_seconds() - t0_;
  const double every = style_.live ? kLiveEvery : style_.interval;
  if (!force && last_ >= 0.0 && t - last_ < every) return;
  last_ = t;
  if (style_.live) {
    // "\033[K" clears the rest of the line (the previous text may have been longer)
    std::fprintf(stream_, "\r%s%s\033[K", prefix_.c_str(), text.c_str());
    open_ = true;
  } else {
    std::fprintf(stream_, "%s%s\n", prefix_.c_str(), text.c_str());
  }
  std::fflush(stream_);
}

void ProgressLine::finish() {
  if (!open_) return;
  std::fputc('\n', stream_);
  std::fflush(stream_);
  open_ = false;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  char buf[48];
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  return buf;
}

double EtaEstimator::fraction() const {
  if (total_ <= 0.0) return 0.0;
  return std::clamp(done() / total_, 0.0, 1.0);
}

std::optional<double> EtaEstimator::eta_seconds() const {
  if (done_ <= 0.0 || elapsed_ <= 0.0) return std::nullopt;
  const double left = std::max(0.0, total_ - done());
  return left * elapsed_ / done_;
}

}  // namespace granpen
