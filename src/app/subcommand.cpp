#include "subcommand.hpp"

#include <exception>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/run.hpp"
#include "pierflow/site/site_error.hpp"

namespace pierflow::app {

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const site::SiteError& e) {
    for (const site::Diagnostic& d : e.diagnostics()) std::cerr << site::to_string(d) << '\n';
    return kExitBadInput;
  } catch (const InputError& e) {
    fmt::print(std::cerr, "pierflow: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(std::cerr, "pierflow: error: {}\n", e.what());
    return kExitFailure;
  }
}

}  // namespace pierflow::app
