// The time step against the contact law's own time scales (docs/physics.md 2.5, 6.3), in one place:
// the contact time that the start-up log, the packing's step and the instability message quote,
// and the start-up refusal of a step beyond AB3's stability limit for the stiffest contact mode.
#pragma once

#include <string>

#include "simulate/dem/contact/contact_law.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

// The impact speed at which the contact time is quoted and the packing's step is chosen: a fast
// ordinary impact in a bubbling bed (docs/physics.md 2.5 table).
inline constexpr double c_checkImpactSpeed_m_s = 2.0;
// Steps per pair contact at c_checkImpactSpeed_m_s below which an instability is put down to the
// time step (the paper's 1.25 us gives 21, docs/physics.md 2.5); at or above it the message says
// the step resolves the contacts and points elsewhere.
inline constexpr double c_minStepsPerContact = 20.0;
// The fastest impact the stability limit must hold for: a bubble's wake or a splash (the 5 m/s
// impacts of tests/simulate/dem/impact_test.cpp). The modes stiffen as v^{1/5} (Hertz).
inline constexpr double c_fastestImpactSpeed_m_s = 5.0;

// AB3's stability bounds on omega dt for the two contact modes (docs/physics.md 6.2, 6.3):
//  - normal: x and v both by AB3, so each eigenvalue +-i omega_n is AB3 on the imaginary axis,
//    stable for omega_n dt <= 0.7236;
//  - tangential: the spring is advanced by forward Euler, s_{n+1} = s_n + dt u_n, and the force
//    -k_t s_{n+1} drives the contact-point velocity u by AB3. With z the growth factor per step,
//    12 z (z - 1)^2 + (omega_t dt)^2 (23 z^2 - 16 z + 5) = 0, whose roots stay in |z| <= 1 up to
//    the point where z = -1 is a root: -48 + 44 (omega_t dt)^2 = 0, omega_t dt = sqrt(12/11).
inline constexpr double c_ab3NormalModeLimit = 0.7236;
inline constexpr double c_ab3TangentialModeLimit = 1.0444659357341870;  // sqrt(12/11)

// Duration of a head-on collision of two particles of this radius and mass at `speed` under the
// scene's contact law (m* = m/2, R* = r/2).
double pairContactTime_s(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s);

// The stiff modes (rad/s) of two particles of this radius and mass in contact, and of one on a
// wall, at the peak overlap of a head-on impact at `speed`.
ContactModeRates pairModeRates(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s);
ContactModeRates wallModeRates(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s);

// The largest AB3 step for the smallest particle (radius, mass) at c_fastestImpactSpeed_m_s, and
// which mode sets it.
struct Ab3StepLimit {
  double step_s = 0.0;
  double rate_1_s = 0.0;     // omega of the limiting mode
  double bound = 0.0;        // its omega dt bound
  const char* mode = "";     // "tangential" or "normal"
  const char* contact = "";  // "pair" or "wall"
};
Ab3StepLimit ab3StepLimit(const DemConfig& c, double radius_m, double mass_kg);

// Start-up check: with AB3, integration.time_step_s beyond ab3StepLimit is an InstabilityError
// (the run would be unstable) naming the key, the limit and the mode, before the first step.
void checkContactTimeStep(const DemConfig& c, double radius_m, double mass_kg);

}  // namespace fbmr::dem
