// The public face of the run page's axis (src/io/axis.h), for pages drawn elsewhere.
#include "chop/chop.h"
#include "io/axis.h"

namespace chop {

std::vector<double> axis_ticks(double end, int at_most) { return io::round_ticks(end, at_most); }

}  // namespace chop
