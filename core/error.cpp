#include "core/error.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace granpen {

bool Range::contains(double value) const {
  if (!std::isfinite(value)) return false;
  switch (lo_bound) {
    case Bound::kOpen: if (!(value > lo)) return false; break;
    case Bound::kClosed: if (!(value >= lo)) return false; break;
    case Bound::kNone: break;
  }
  switch (hi_bound) {
    case Bound::kOpen: if (!(value < hi)) return false; break;
    case Bound::kClosed: if (!(value <= hi)) return false; break;
    case Bound::kNone: break;
  }
  return true;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

std::string Range::describe(double scale, std::string_view unit) const {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on chains of operator+ here.
  std::string out;
  const std::string l = format_number(lo / scale);
  const std::string h = format_number(hi / scale);
  if (lo_bound == Bound::kNone && hi_bound == Bound::kNone) return "any finite value";
  if (hi_bound == Bound::kNone) {
    out.append(lo_bound == Bound::kOpen ? "> " : ">= ").append(l);
  } else if (lo_bound == Bound::kNone) {
    out.append(hi_bound == Bound::kOpen ? "< " : "<= ").append(h);
  } else {
    out.append(lo_bound == Bound::kOpen ? "(" : "[").append(l).append(", ").append(h);
    out.append(hi_bound == Bound::kOpen ? ")" : "]");
  }
  if (!unit.empty()) out.append(" ").append(unit);
  return out;
}

void require_in_range(std::string_view what, double value_si, const Range& range, double scale,
                      std::string_view unit) {
  if (range.contains(value_si)) return;
  std::string msg(what);
  msg.append(" = ").append(format_number(value_si / scale));
  if (!unit.empty()) msg.append(" ").append(unit);
  msg.append(" must be ");
  // inf passes a one-sided "> 0" test on paper but is never a usable value: say so.
  if (!std::isfinite(value_si)) msg.append("finite and ");
  const bool interval = range.lo_bound != Bound::kNone && range.hi_bound != Bound::kNone;
  if (interval) msg.append("in ");
  msg.append(range.describe(scale, unit));
  throw InputError(msg);
}

}  // namespace granpen
