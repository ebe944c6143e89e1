// SimProgram: axis lookup by name.
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

int SimProgram::AxisIndex(const std::string& name) const {
  for (size_t i = 0; i < axes.size(); ++i) {
    if (axes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace glidepath::host
