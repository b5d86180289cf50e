#pragma once
// The shared front end of granpen's executables (`granpen` and `granpen-fem`): parses the command
// line against the registered subcommands (app/command.hpp), runs the chosen one and turns its
// errors into one line "granpen <sub>: error: <message>" with the documented exit code.
namespace granpen::app {

/// Parses argv, runs the subcommand it names and returns the process exit code.
int run_command_line(int argc, char** argv);

}  // namespace granpen::app
