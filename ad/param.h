// Parameter identity: every differentiable scalar of the scene is a ParamIndex into one flat
// gradient vector that the core layer allocates.
#pragma once

#include <cstdint>

namespace psdr::ad {

using ParamIndex = std::uint32_t;

// "Not a parameter": a lane or texture whose values are constants.
inline constexpr ParamIndex kNoParam = 0xffffffffu;

}  // namespace psdr::ad
