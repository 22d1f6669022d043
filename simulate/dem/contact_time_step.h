// The time step against the contact law's own time scales (docs/physics.md 2.5), in one place:
// the contact time that the start-up log, the packing's step and the instability message quote.
#pragma once

#include <string>

#include "simulate/dem/contact/contact_law.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

// The impact speed at which the contact time is quoted and the packing's step is chosen: a fast
// ordinary impact in a bubbling bed (docs/physics.md 2.5 table).
inline constexpr double c_checkImpactSpeed_m_s = 2.0;
// Duration of a head-on collision of two particles of this radius and mass at `speed` under the
// scene's contact law (m* = m/2, R* = r/2).
double pairContactTime_s(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s);

}  // namespace fbmr::dem
