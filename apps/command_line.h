#pragma once
/// @file
/// What every command-line tool does with its flags and its failures: --help prints and
/// exits 0; a bad flag or bad input prints one line naming the tool and exits 2; any other
/// failure prints one line and exits 1.

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <optional>
#include <string>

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

/// A flag whose value must be > 0 (`strict`) or ≥ 0, in `unit` ("m", "kg", "" for a count).
/// CLI11's PositiveNumber and NonNegativeNumber answer a bad value with their range printed as
/// two 300-digit numbers ("not in range 0.000000 to 17976931348623157…"); this says what is
/// wanted: "--placement-sigma: -1: must be >= 0 m". Not a number, NaN and ±inf are refused too.
inline CLI::Validator Bounded(bool strict, const std::string& unit) {
  const std::string bound = std::string(strict ? "> 0" : ">= 0") + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [strict, bound](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value)) return text + ": not a finite number";
        return (strict ? value > 0 : value >= 0) ? std::string() : text + ": must be " + bound;
      },
      bound);
}
inline CLI::Validator Positive(const std::string& unit) { return Bounded(true, unit); }
inline CLI::Validator NonNegative(const std::string& unit) { return Bounded(false, unit); }

/// Runs a tool's body and maps what it throws to exit codes: std::invalid_argument (bad
/// input, its message names the file or field) → 2, anything else → 1, each as one line on
/// stderr prefixed with the tool's name. Otherwise the body's own exit code.
inline int RunTool(const char* tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace grasp::io
