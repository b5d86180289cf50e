#include "core/schema.hpp"

#include <algorithm>
#include <numeric>

namespace granpen {

double ParamSpec::shown_scale() const {
  return shown_unit.empty() ? 1.0 : unit_factor(shown_unit, dim, key);
}

void ParamSpec::check(double value_si) const {
  require_in_range(what, value_si, range, shown_scale(), shown_unit);
}

double ParamSpec::parse(std::string_view text) const {
  const double v = parse_quantity(text, dim, what);
  check(v);
  return v;
}

std::string ParamSpec::help_line() const {
  std::string s(help);
  s += " [";
  s += shown_unit.empty() ? std::string(si_unit(dim).empty() ? "-" : si_unit(dim))
                          : std::string(shown_unit);
  s += "; " + range.describe(shown_scale(), "");
  if (default_si) s += "; default " + format_number(*default_si / shown_scale());
  s += "]";
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  std::iota(prev.begin(), prev.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::optional<std::string> nearest(std::string_view word,
                                   const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = ~std::size_t{0};
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  // Suggest only when at most about a third of the letters differ.
  if (best && best_d <= std::max<std::size_t>(2, word.size() / 3)) return best;
  return std::nullopt;
}

}  // namespace granpen
