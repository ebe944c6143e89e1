// SimProgram: axis lookup by name, axes from the scenario.
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

int SimProgram::AxisIndex(const std::string& name) const {
  for (size_t i = 0; i < axes.size(); ++i) {
    if (axes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<SimAxis> SimAxesOf(const Scenario& scenario) {
  std::vector<SimAxis> axes;
  for (const AxisSpec& spec : scenario.axes) {
    axes.push_back(SimAxis{spec.name, spec.unit, spec.counts_per_unit, spec.v_max, spec.a_max});
  }
  return axes;
}

}  // namespace glidepath::host
