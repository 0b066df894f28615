// The float overloads of the math vocabulary, so that estimator code written once over T calls
// sqrt/select/clamp/... unqualified whether T is float, a packet or a taped type.
#pragma once

#include <cmath>

#include <psdr/ad/packet.h>

namespace psdr::ad {

PSDR_AD_INLINE float select(bool m, float a, float b) { return m ? a : b; }
PSDR_AD_INLINE int select(bool m, int a, int b) { return m ? a : b; }
PSDR_AD_INLINE bool any(bool m) { return m; }
PSDR_AD_INLINE bool all(bool m) { return m; }

PSDR_AD_INLINE float sqrt(float x) { return std::sqrt(x); }
PSDR_AD_INLINE float rsqrt(float x) { return 1.f / std::sqrt(x); }
PSDR_AD_INLINE float abs(float x) { return std::fabs(x); }
PSDR_AD_INLINE float floor(float x) { return std::floor(x); }
// Ties resolve to the first operand; the taped min/max send the gradient there too.
PSDR_AD_INLINE float min(float a, float b) { return b < a ? b : a; }
PSDR_AD_INLINE float max(float a, float b) { return a < b ? b : a; }
PSDR_AD_INLINE float clamp(float x, float lo, float hi) { return min(max(x, lo), hi); }
PSDR_AD_INLINE float fma(float a, float b, float c) { return std::fma(a, b, c); }
PSDR_AD_INLINE float exp(float x) { return std::exp(x); }
PSDR_AD_INLINE float log(float x) { return std::log(x); }
PSDR_AD_INLINE float sin(float x) { return std::sin(x); }
PSDR_AD_INLINE float cos(float x) { return std::cos(x); }
// acos clamps to [-1, 1] so that rounding just outside the domain does not produce NaN.
PSDR_AD_INLINE float acos(float x) { return std::acos(std::fmin(std::fmax(x, -1.f), 1.f)); }
PSDR_AD_INLINE float atan2(float y, float x) { return std::atan2(y, x); }
PSDR_AD_INLINE float pow(float x, float y) { return std::pow(x, y); }
PSDR_AD_INLINE int to_int(float x) { return int(x); }

PSDR_AD_INLINE float value(float x) { return x; }
PSDR_AD_INLINE float detach(float x) { return x; }

}  // namespace psdr::ad
