// Constants shared by every stage: π, the degree/radian factors and an infinity (one definition, so no
// file keeps its own copy under another name).
#pragma once

#include <limits>
#include <numbers>

namespace gearopt {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;  ///< degrees → radians
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;  ///< radians → degrees
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace gearopt
