#pragma once
// `granpen dem export-liggghts CASE.toml DIR`: the nested subcommand that writes a DEM case as
// a LIGGGHTS input deck (dem/liggghts_export.hpp). app/cmd_dem.cpp adds it to `granpen dem`
// (the registry knows only top-level subcommands) and calls its runner when it was given.
#include <CLI/CLI.hpp>

#include "app/command.hpp"

namespace granpen::app {

struct NestedCommand {
  CLI::App* app = nullptr;  // parsed() tells whether it was given
  Runner run;
};

/// Adds `export-liggghts` under `dem`.
NestedCommand add_dem_export_liggghts(CLI::App& dem);

}  // namespace granpen::app
