// cli/main.cpp -- the `agingshear` command: parses, dispatches, turns errors into exit code 2.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  auto app = cli::make_app();
  try {
    app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app->exit(e);  // --help, --version
    // Any other parse error: one line in the suite's words, exit code 2 (as for bad values).
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::cerr << "agingshear: error: " << what << " (see --help)\n";
    return core::kErrorExitCode;
  } catch (const core::Error& e) {
    std::cerr << "agingshear: error: " << e.what() << "\n";
    return core::kErrorExitCode;
  } catch (const std::exception& e) {
    std::cerr << "agingshear: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
