// Instantiates a segment queue, so that the header is compiled under the core's own rules.
#include "glidepath/segment_queue/segment_queue.h"

#include "glidepath/segment/segment.h"

namespace glidepath {

template class SpscQueue<Segment<kDefaultMaxAxes>>;
template class SegmentQueue<Segment<kDefaultMaxAxes>, 16>;

}  // namespace glidepath
