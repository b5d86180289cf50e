// `granpen fem` in granpen's --help. The command itself is the program granpen-fem (app/fem/):
// main.cpp executes it before parsing when the first argument is `fem`; should the parser reach
// this entry all the same, it runs granpen-fem with the arguments that follow.
#include <memory>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/fem_program.hpp"

namespace {

const granpen::app::Registration reg{"fem", 35, [](CLI::App& parent) -> granpen::app::Runner {
  auto* sub = parent.add_subcommand(
      "fem",
      "finite-element cross-check: rigid punch or cone into an elasto-plastic Mohr-Coulomb "
      "layer (runs the program granpen-fem; granpen fem --help lists its options)");
  sub->allow_extras();
  sub->prefix_command();
  sub->set_help_flag();
  return [sub]() -> int {
    std::vector<std::string> args{"granpen", "fem"};
    for (const auto& a : sub->remaining()) args.push_back(a);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    return granpen::app::exec_fem_program(argv.data());
  };
}};

}  // namespace
