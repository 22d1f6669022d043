#include "simulate/dem/contact_time_step.h"

#include <limits>
#include <string_view>

#include "common/errors.h"
#include "common/format.h"
#include "simulate/dem/contact/contact_laws.h"

namespace fbmr::dem {

namespace {
double estar(const ContactMaterial& a, const ContactMaterial& b) {
  return contact::effectiveYoungs(a.youngs_pa, a.poisson, b.youngs_pa, b.poisson);
}
double gstar(const ContactMaterial& a, const ContactMaterial& b) {
  return contact::effectiveShear(a.youngs_pa, a.poisson, b.youngs_pa, b.poisson);
}
}  // namespace

double pairContactTime_s(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s) {
  const ContactMaterial& m = c.particle;
  return withContactLaw(m.law, [&](auto law) {
    return decltype(law)::contactTime_s(m, estar(m, m), 0.5 * radius_m, 0.5 * mass_kg, speed_m_s);
  });
}

ContactModeRates pairModeRates(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s) {
  const ContactMaterial& m = c.particle;
  return withContactLaw(m.law, [&](auto law) {
    return decltype(law)::modeRates(m, estar(m, m), gstar(m, m), 0.5 * radius_m, 0.5 * mass_kg, speed_m_s);
  });
}

ContactModeRates wallModeRates(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s) {
  const ContactMaterial& w = c.wall;
  return withContactLaw(w.law, [&](auto law) {
    return decltype(law)::modeRates(w, estar(c.particle, w), gstar(c.particle, w), radius_m, mass_kg, speed_m_s);
  });
}

Ab3StepLimit ab3StepLimit(const DemConfig& c, double radius_m, double mass_kg) {
  const double v = c_fastestImpactSpeed_m_s;
  const ContactModeRates pair = pairModeRates(c, radius_m, mass_kg, v), wall = wallModeRates(c, radius_m, mass_kg, v);
  Ab3StepLimit best;
  best.step_s = std::numeric_limits<double>::infinity();
  auto consider = [&](double rate, double bound, const char* mode, const char* contact) {
    if (rate > 0.0 && bound / rate < best.step_s) best = {bound / rate, rate, bound, mode, contact};
  };
  consider(pair.tangential_1_s, c_ab3TangentialModeLimit, "tangential", "pair");
  consider(pair.normal_1_s, c_ab3NormalModeLimit, "normal", "pair");
  consider(wall.tangential_1_s, c_ab3TangentialModeLimit, "tangential", "wall");
  consider(wall.normal_1_s, c_ab3NormalModeLimit, "normal", "wall");
  return best;
}

void checkContactTimeStep(const DemConfig& c, double radius_m, double mass_kg) {
  if (c.integrator != Integrator::ab3 || !c.contacts) return;
  const Ab3StepLimit limit = ab3StepLimit(c, radius_m, mass_kg);
  const double dt = c.timeStep_s;
  if (dt <= limit.step_s) return;
  const bool tangential = std::string_view(limit.mode) == "tangential";
  throw InstabilityError(
      "integration.time_step_s = " + formatted("%.3g", dt) + " s is beyond AB3's stability limit " +
      formatted("%.3g", limit.step_s) + " s for the " + limit.mode + " contact mode (" +
      (tangential ? "omega_t = sqrt(7 k_t / (2 m*))" : "omega_n = sqrt(k_n,eff / m*)") + " = " +
      formatted("%.3g", limit.rate_1_s) + " 1/s of a " + limit.contact + " contact at the peak overlap of a " +
      formatted("%g", c_fastestImpactSpeed_m_s) + " m/s impact, radius " + formatted("%.3g", radius_m) +
      " m: omega dt = " + formatted("%.3g", limit.rate_1_s * dt) + " > " + formatted("%.4g", limit.bound) +
      "); the contact's " + (tangential ? "tangential spring" : "overlap") +
      " would grow instead of oscillating (docs/physics.md 6.3)");
}

}  // namespace fbmr::dem
