// CostBreakdown as bytes, for the exchange between processes: it holds a
// string (the message), so it is not trivially copyable. Every double goes
// as its 8 bytes, so the decoded costs are the same bits and every process
// aggregates the same numbers (analysis/scenario_partition.h).
#pragma once

#include <span>
#include <vector>

#include "core/sim/cost.h"

namespace usvtune {

// Appends `items` to `out`, one after another.
void EncodeCostBreakdowns(std::span<const CostBreakdown> items, std::vector<char>* out);
// Decodes exactly items.size() of them from `bytes`; throws
// std::runtime_error when the bytes do not hold that many.
void DecodeCostBreakdowns(std::span<const char> bytes, std::span<CostBreakdown> items);

}  // namespace usvtune
