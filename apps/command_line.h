#pragma once
/// @file
/// What every command-line tool does with its flags: --help prints and exits 0; a bad flag
/// prints one line naming the tool and exits 2 (the exit code of bad input).

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>

namespace grasp::io {

/// Parses argv into `app`. Returns the exit code when the program should stop now
/// (help shown, or a bad flag reported on stderr), std::nullopt to go on.
inline std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv, const char* tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << tool << ": " << e.what() << " (see --help)\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace grasp::io
