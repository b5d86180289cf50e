// The command line shared by granpen's executables: parse, run the chosen subcommand, report
// errors in one line (app/cli.hpp).
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>

#include "app/cli.hpp"
#include "app/command.hpp"
#include "core/error.hpp"
#include "core/version.hpp"

namespace granpen::app {

std::vector<RegisteredCommand>& command_registry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

Registration::Registration(std::string name, int order, Factory factory) {
  command_registry().push_back({std::move(name), order, std::move(factory)});
}

}  // namespace granpen::app

int granpen::app::run_command_line(int argc, char** argv) {
  using namespace granpen::app;
  CLI::App app{
      "granpen: resistive force on a cone or punch pushed into a dry or wet granular layer.\n"
      "Closed form (WG-MALT), slip-line fields and DEM, checked against each other.\n"
      "Values are SI unless a unit suffix is given (28.6mm, 30deg, 2.1kPa).",
      "granpen"};
  app.set_version_flag("--version", std::string("granpen ") + granpen::kVersion);
  app.require_subcommand(1);

  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::map<std::string, Runner> runners;
  for (const auto& cmd : registry) runners[cmd.name] = cmd.factory(app);

  std::string active = "granpen";
  // Name the subcommand in error messages, also when the error comes from an option callback
  // during parsing.
  auto name_active = [&] {
    for (auto* sub : app.get_subcommands()) active = "granpen " + sub->get_name();
  };
  try {
    app.parse(argc, argv);
    for (auto* sub : app.get_subcommands()) {
      active = "granpen " + sub->get_name();
      return runners.at(sub->get_name())();
    }
    return kExitInputError;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11's usage errors in granpen's form: one line, the prefix, exit 2.
    name_active();
    std::string msg = e.what();
    for (char& ch : msg)
      if (ch == '\n') ch = ' ';
    std::cerr << active << ": error: " << msg << " (" << active << " --help lists the options)\n";
    return kExitInputError;
  } catch (const granpen::InputError& e) {
    name_active();
    std::cerr << active << ": error: " << e.what() << "\n";
    return kExitInputError;
  } catch (const granpen::FileError& e) {
    name_active();
    std::cerr << active << ": error: " << e.what() << "\n";
    return kExitFileError;
  } catch (const granpen::ComputeError& e) {
    name_active();
    std::cerr << active << ": error: " << e.what() << "\n";
    return kExitComputeError;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the output layer did not foresee (a loop of links, ...): a file error naming it.
    name_active();
    std::cerr << active << ": error: '" << e.path1().string() << "': " << e.code().message() << "\n";
    return kExitFileError;
  } catch (const std::exception& e) {
    std::cerr << active << ": internal error: " << e.what() << "\n";
    return 1;
  }
}
