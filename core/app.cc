#include "core/app.h"

#include "core/interrupt.h"

#include <cstdlib>
#include <iostream>
#include <thread>

#include "core/error.h"

namespace ddvnb {

void AddConfigFlags(CLI::App* command, ConfigFlags* flags, bool required) {
  auto* option = command->add_option("--config", flags->path, "YAML config file")->check(CLI::ExistingFile);
  if (required) option->required();
  command->add_option("--set", flags->overrides, "Override a config key: dotted.key=value (repeatable)")
      ->each([](const std::string& assignment) { ParseOverride(assignment); });
}

CLI::Validator FiniteRange(double low, double high) {
  const std::string range = Cat("[", low, ", ", high, "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(value >= low && value <= high))
          return Cat("must be a number in ", range, " (got ", text, ")");
        return "";
      },
      range);
}

int ConfigureThreads() {
  int threads = static_cast<int>(std::thread::hardware_concurrency());
  if (const char* value = std::getenv("DDVNB_THREADS")) {
    char* end = nullptr;
    const long parsed = std::strtol(value, &end, 10);
    if (end == value || *end != '\0' || parsed < 1 || parsed > 1024)
      throw Error(Cat("DDVNB_THREADS must be a positive integer (got '", value, "')"));
    threads = static_cast<int>(parsed);
  }
  threads = std::max(threads, 1);
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), /*overwrite=*/0);
  return threads;
}

int RunApp(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: prints the selected subcommand's help
    std::cerr << app.get_name() << ": " << e.what() << " (see --help)\n";
    return 2;
  } catch (const InterruptedError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace ddvnb
