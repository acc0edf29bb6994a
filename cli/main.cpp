// cli/main.cpp -- the `agingshear` command: parses, dispatches, turns errors into exit code 2.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  auto app = cli::make_app();
  try {
    app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app->exit(e);
  } catch (const core::Error& e) {
    std::cerr << "agingshear: error: " << e.what() << "\n";
    return core::kErrorExitCode;
  } catch (const std::exception& e) {
    std::cerr << "agingshear: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
