// Physical constants, each with its source (docs/style.md practice 11).
#pragma once

namespace fbmr {

// Gyromagnetic ratio of 1H, as used by the paper (section 3.3, below eq 8).
inline constexpr double c_gyromagneticRatio_rad_s_T = 2.675e8;

// Standard gravity (docs/physics.md section 10).
inline constexpr double c_standardGravity_m_s2 = 9.81;

inline constexpr double c_pi = 3.14159265358979323846;

}  // namespace fbmr
