#pragma once
// Subcommands register themselves: one file in apps/ per subcommand, no central list to edit.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "apps/options.hpp"

namespace gaitlab::cli {

struct Command {
  std::string name;
  std::string description;
  std::function<void(CLI::App&)> setup;  // adds options and a callback to the subcommand
};

std::vector<Command>& commands();

struct Register {
  Register(std::string name, std::string description, std::function<void(CLI::App&)> setup) {
    commands().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace gaitlab::cli
