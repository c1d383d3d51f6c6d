#include "analysis/scenario_partition.h"

#include <algorithm>

namespace usvtune {

std::pair<int, int> ContiguousBlock(int n, int parts, int index) {
  const int base = n / parts, extra = n % parts;
  const int begin = index * base + std::min(index, extra);
  return {begin, begin + base + (index < extra ? 1 : 0)};
}

}  // namespace usvtune
