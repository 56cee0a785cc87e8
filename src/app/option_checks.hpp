#pragma once
// Checks of numeric command-line values whose messages a user can read: the value given and
// the accepted range in plain figures (CLI11's own PositiveNumber prints the largest double in
// full).
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace pierflow::app {

namespace detail {

// The value of `text` as a number; an error message when it is not one.
inline std::string parse_number(const std::string& text, double& value) {
  if (!CLI::detail::lexical_cast(text, value)) return fmt::format("not a number: '{}'", text);
  return {};
}

}  // namespace detail

// A value greater than zero (a spacing, a duration, a count of threads or steps).
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0.0;
        if (std::string error = detail::parse_number(text, value); !error.empty()) return error;
        if (!(value > 0.0)) return fmt::format("must be greater than 0 (got {})", text);
        return std::string();
      },
      "> 0", "POSITIVE");
}

// A value in [low, high].
inline CLI::Validator in_range(double low, double high) {
  return CLI::Validator(
      [low, high](std::string& text) {
        double value = 0.0;
        if (std::string error = detail::parse_number(text, value); !error.empty()) return error;
        if (!(value >= low && value <= high)) {
          return fmt::format("must be in [{:g}, {:g}] (got {})", low, high, text);
        }
        return std::string();
      },
      fmt::format("in [{:g}, {:g}]", low, high), "RANGE");
}

}  // namespace pierflow::app
