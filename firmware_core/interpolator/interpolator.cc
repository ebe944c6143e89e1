// Instantiates the default interpolator, so that the header is compiled under the core's own rules
// (and for every cross target) even before a firmware uses it.
#include "glidepath/interpolator/interpolator.h"

namespace glidepath {

template class Interpolator<kDefaultMaxAxes, 16>;

}  // namespace glidepath
