// Prescribed-motion ("kinematic") scenes: particles placed at random in the tube and moved by an
// analytic axial velocity field, with no contact mechanics and no fluid (docs/scenes.md).
// Their known answers are what the averaging and MR stages are tested against.
//
// Fields (V = motion.velocity_m_s, R = bed radius, T = motion.period_s):
//   plug         v_z = V
//   gulf_stream  v_z = V (1 - 2 r^2 / R^2)      (zero net flux over the tube cross-section)
//   rest         v_z = 0
//   pulsed       v_z = V sin(2 pi t / T)        (time-dependent: for sampling-order tests)
// z is periodic on [0, motion.bed_height_m): a particle leaving the top re-enters at the bottom.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "common/choice.h"

namespace fbmr {

class Scene;

enum class KinematicFieldKind { plug, gulfStream, rest, pulsed };
// The names of motion.field.
inline constexpr ChoiceTable<KinematicFieldKind, 4> c_kinematicFieldNames{
    {{"plug", KinematicFieldKind::plug},
     {"gulf_stream", KinematicFieldKind::gulfStream},
     {"rest", KinematicFieldKind::rest},
     {"pulsed", KinematicFieldKind::pulsed}}};

struct KinematicConfig {
  KinematicFieldKind field = KinematicFieldKind::plug;
  double velocity_m_s = 0.1;
  double period_s = 0.06;
  double bedHeight_m = 0.03;
  double bedRadius_m = 0.022;
  std::size_t count = 0;
  double diameter_m = 1.2e-3;
  double diameterSpread = 0.0;
  std::uint64_t seed = 1;

  static KinematicConfig fromScene(const Scene& scene);
};

// Axial velocity of the field at radius r and time t (m/s). Stateless law, per the table above.
double kinematicVelocity(KinematicFieldKind field, double V_m_s, double r_m, double R_m, double t_s,
                         double period_s) noexcept;
// Axial displacement since t = 0 of a particle at radius r (m): the time integral of the above.
double kinematicDisplacement(KinematicFieldKind field, double V_m_s, double r_m, double R_m, double t_s,
                             double period_s) noexcept;

class KinematicMotion {
 public:
  explicit KinematicMotion(const KinematicConfig& config);
  std::size_t count() const noexcept { return radius_.size(); }
  std::span<const double> radius() const noexcept { return radius_; }
  // Positions (N x 3, m) and velocities (N x 3, m/s) at time t.
  void evaluate(double t_s, std::span<double> position, std::span<double> velocity) const;

 private:
  KinematicConfig config_;
  std::vector<double> x0_, y0_, z0_, r_, radius_;
};

}  // namespace fbmr
