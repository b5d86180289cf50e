#pragma once
// Command-line options that carry physical quantities: the value needs a unit ("28.6mm",
// "30deg"; a bare 0 or a dimensionless number needs none), is converted to SI once and checked
// against the parameter's declared range (core/schema.hpp).
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/schema.hpp"

namespace granpen::app {

/// Adds `flag` (e.g. "--radius") to `sub`; on parse the text is converted and checked by `spec`
/// (a bad value throws granpen::InputError naming the parameter and its range).
inline CLI::Option* add_quantity(CLI::App* sub, const std::string& flag,
                                 std::optional<double>& target, const ParamSpec& spec) {
  return sub->add_option_function<std::string>(
      flag, [&target, spec, flag](const std::string& text) {
        target = spec.parse(text, ValueSite::flag(flag, spec.key));
      },
      spec.help_line());
}

}  // namespace granpen::app
