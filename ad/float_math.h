// The float overloads of the math vocabulary, so that estimator code written once over T calls
// sqrt/select/clamp/... unqualified whether T is float, a packet or a taped type.
#pragma once

#include <cmath>

namespace psdr::ad {

inline float select(bool m, float a, float b) { return m ? a : b; }
inline int select(bool m, int a, int b) { return m ? a : b; }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }

inline float sqrt(float x) { return std::sqrt(x); }
inline float rsqrt(float x) { return 1.f / std::sqrt(x); }
inline float abs(float x) { return std::fabs(x); }
inline float floor(float x) { return std::floor(x); }
// Ties resolve to the first operand; the taped min/max send the gradient there too.
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return a < b ? b : a; }
inline float clamp(float x, float lo, float hi) { return min(max(x, lo), hi); }
inline float fma(float a, float b, float c) { return std::fma(a, b, c); }
inline float exp(float x) { return std::exp(x); }
inline float log(float x) { return std::log(x); }
inline float sin(float x) { return std::sin(x); }
inline float cos(float x) { return std::cos(x); }
// acos clamps to [-1, 1] so that rounding just outside the domain does not produce NaN.
inline float acos(float x) { return std::acos(std::fmin(std::fmax(x, -1.f), 1.f)); }
inline float atan2(float y, float x) { return std::atan2(y, x); }
inline float pow(float x, float y) { return std::pow(x, y); }
inline int to_int(float x) { return int(x); }

inline float value(float x) { return x; }
inline float detach(float x) { return x; }

}  // namespace psdr::ad
