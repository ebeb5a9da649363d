#pragma once
// What every ddvnb command shares: the --config / --set flags, the thread budget, and the one-line error exit.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/config.h"

namespace ddvnb {

struct ConfigFlags {
  std::string path;
  std::vector<std::string> overrides;  // dotted.key=value
  ConfigReader Read() const { return ConfigReader::FromFile(path, overrides); }
};

// Adds --config FILE (required or not) and repeated --set dotted.key=value.
void AddConfigFlags(CLI::App* command, ConfigFlags* flags, bool required = true);

// A flag's check: a finite number in [low, high] (CLI::Range lets NaN through). The message names the range.
CLI::Validator FiniteRange(double low, double high);

// The threads a command should use: DDVNB_THREADS if set, else the hardware's. Sets LP_NUM_THREADS (llvmpipe)
// to the same unless the user set it. Torch apps pass the result to at::set_num_threads first thing in main.
int ConfigureThreads();

// Parses and runs `app`: exit 0 on success, 2 with "<app>: <message>" on one line for bad input of any kind
// (ddvnb::Error, CLI11's parse errors, other exceptions).
int RunApp(CLI::App& app, int argc, char** argv);


}  // namespace ddvnb
