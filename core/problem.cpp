#include "core/problem.hpp"

namespace gaitlab {

// Out of line: inlined into every includer, the string concatenation raises GCC 12's false
// -Wrestrict (see tests/optimisers/test_problems.hpp).
std::vector<IndicatorAxis> Problem::indicator_space() const {
  std::vector<IndicatorAxis> axes;
  const auto info = objectives();
  for (std::size_t k = 0; k < info.size(); ++k) {
    const bool neg = info[k].sense == Sense::maximise;
    axes.push_back({neg ? "neg_" + info[k].name : info[k].name, false, k, neg, false});
  }
  return axes;
}

}  // namespace gaitlab
