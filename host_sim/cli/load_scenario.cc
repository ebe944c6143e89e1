// LoadScenario: one place where a command's input file becomes a Scenario.
#include "load_scenario.h"

namespace glidepath::host::cli {

Scenario LoadScenario(const std::string& file, std::optional<uint32_t> tick_hz) {
  return ReadScenarioFile(file, tick_hz);
}

}  // namespace glidepath::host::cli
