// The error handling every recorder tool's main shares (tp-export, tp-plot-run, tp-replay).
#pragma once

#include <exception>
#include <iostream>

#include "recorder/bag.hpp"

namespace tp::recorder {

/// Runs a tool's body and returns its exit code. A BagError (missing or damaged run file) is
/// exit code 2, any other error 1; each is printed with the tool's name.
template <class Body>
int run_tool(const char* name, Body&& body) {
  try {
    return body();
  } catch (const BagError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tp::recorder
