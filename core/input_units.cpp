#include "core/input_units.hpp"

#include <algorithm>
#include <iostream>

namespace granpen {

InputUnitLog& InputUnitLog::instance() {
  static InputUnitLog log;
  return log;
}

void InputUnitLog::record(InputUnit u) {
  const std::lock_guard lock(mutex_);
  for (auto& old : inputs_)
    if (old.parameter == u.parameter && old.from == u.from) {
      old = std::move(u);  // the same input read again (a case file loaded twice)
      return;
    }
  inputs_.push_back(std::move(u));
}

void InputUnitLog::warn(const std::string& line) {
  const std::lock_guard lock(mutex_);
  if (std::find(warnings_.begin(), warnings_.end(), line) != warnings_.end()) return;
  warnings_.push_back(line);
  std::cerr << "warning: " << line << "\n";
}

nlohmann::json InputUnitLog::json() const {
  const std::lock_guard lock(mutex_);
  nlohmann::json j = nlohmann::json::object();
  for (const auto& u : inputs_) {
    std::string key = u.parameter;
    if (j.contains(key)) key += " (" + u.from + ")";
    j[key] = {{"written", u.written}, {"unit", u.unit}, {"si", u.si}, {"si_unit", u.si_unit},
              {"from", u.from}};
  }
  return j;
}

std::vector<std::string> InputUnitLog::warnings() const {
  const std::lock_guard lock(mutex_);
  return warnings_;
}

void InputUnitLog::clear() {
  const std::lock_guard lock(mutex_);
  inputs_.clear();
  warnings_.clear();
}

nlohmann::json input_units_json() { return InputUnitLog::instance().json(); }

}  // namespace granpen
