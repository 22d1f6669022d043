#include "simulate/dem/contact_time_step.h"

#include "simulate/dem/contact/contact_laws.h"

namespace fbmr::dem {

namespace {
double estar(const ContactMaterial& a, const ContactMaterial& b) {
  return contact::effectiveYoungs(a.youngs_pa, a.poisson, b.youngs_pa, b.poisson);
}
}  // namespace

double pairContactTime_s(const DemConfig& c, double radius_m, double mass_kg, double speed_m_s) {
  const ContactMaterial& m = c.particle;
  return withContactLaw(m.law, [&](auto law) {
    return decltype(law)::contactTime_s(m, estar(m, m), 0.5 * radius_m, 0.5 * mass_kg, speed_m_s);
  });
}

}  // namespace fbmr::dem
