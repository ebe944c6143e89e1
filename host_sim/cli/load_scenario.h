// The program a command runs, from a scenario JSON file (or, later in this file's life, G-code).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "glidepath/host/scenario/scenario.h"

namespace glidepath::host::cli {

// Reads the scenario in `file`, at the --tick-hz override when given (keyframes fall on the
// ticks of the rate that runs them). Throws InputError for bad input.
Scenario LoadScenario(const std::string& file, std::optional<uint32_t> tick_hz);

}  // namespace glidepath::host::cli
