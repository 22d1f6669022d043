// The pair kernel evaluates four contacts per instruction (simd::Double4); a lane must give the
// bits of the scalar code (which also runs the kernel's last few pairs and the walls), in stick,
// slide, zero-velocity and no-contact cases alike.
// (Double4 by value only between inlined functions: GCC's AVX calling-convention note does not apply.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>

#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact/evaluate_contact.h"

namespace fbmr::dem {
namespace {

using simd::Double4;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Random contacts of the law through evaluateContact, four at once against one at a time.
template <class Law>
void expectLanesGiveTheBitsOfOneAtATime(const ContactMaterial& mat) {
  const double Estar = contact::effectiveYoungs(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const double Gstar = contact::effectiveShear(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const PairConstants k =
      Law::pairConstants(mat, Estar, Gstar, 0.3e-3, 0.5 * 900.0 * 4.0 / 3.0 * std::numbers::pi * 2.16e-10);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sliding = 0, sticking = 0;
  for (int round = 0; round < 2000; ++round) {
    double delta[4];
    Vec n[4], v[4], spring[4];
    for (int l = 0; l < 4; ++l) {
      const double scale = std::pow(10.0, 3.0 * u(rng));  // velocities and springs over 6 decades
      delta[l] = round % 7 == 0 && l == 1 ? 0.0 : 2e-6 * (1.0 + u(rng));
      Vec d{u(rng), u(rng), u(rng)};
      const double len = std::sqrt(dot(d, d));
      n[l] = {d.x / len, d.y / len, d.z / len};
      v[l] = round % 5 == 0 && l == 2 ? Vec{0, 0, 0}
                                      : Vec{1e-3 * scale * u(rng), 1e-3 * scale * u(rng), 1e-3 * scale * u(rng)};
      spring[l] = round % 3 == 0 && l == 0 ? Vec{0, 0, 0}
                                           : Vec{1e-7 * scale * u(rng), 1e-7 * scale * u(rng), 1e-7 * scale * u(rng)};
    }
    Vec3<Double4> n4{
        {n[0].x, n[1].x, n[2].x, n[3].x}, {n[0].y, n[1].y, n[2].y, n[3].y}, {n[0].z, n[1].z, n[2].z, n[3].z}};
    Vec3<Double4> v4{
        {v[0].x, v[1].x, v[2].x, v[3].x}, {v[0].y, v[1].y, v[2].y, v[3].y}, {v[0].z, v[1].z, v[2].z, v[3].z}};
    Vec3<Double4> s4{{spring[0].x, spring[1].x, spring[2].x, spring[3].x},
                     {spring[0].y, spring[1].y, spring[2].y, spring[3].y},
                     {spring[0].z, spring[1].z, spring[2].z, spring[3].z}};
    const Double4 delta4{delta[0], delta[1], delta[2], delta[3]};
    const ContactResultOf<Double4> r4 = evaluateContact<Law>(mat, k, delta4, n4, v4, s4, 1.25e-6);
    for (int l = 0; l < 4; ++l) {
      const Vec before = spring[l];
      const ContactResult r = evaluateContact<Law>(mat, k, delta[l], n[l], v[l], spring[l], 1.25e-6);
      const double got[9] = {r4.force.x[l],    r4.force.y[l], r4.force.z[l], r4.nCrossFt.x[l], r4.nCrossFt.y[l],
                             r4.nCrossFt.z[l], s4.x[l],       s4.y[l],       s4.z[l]};
      const double want[9] = {r.force.x,    r.force.y,   r.force.z,   r.nCrossFt.x, r.nCrossFt.y,
                              r.nCrossFt.z, spring[l].x, spring[l].y, spring[l].z};
      for (int c = 0; c < 9; ++c)
        ASSERT_EQ(bits(got[c]), bits(want[c])) << "round " << round << " lane " << l << " value " << c;
      for (int c = 0; c < 9; ++c) ASSERT_TRUE(std::isfinite(want[c]));
      // Sliding when the spring was reset to the Coulomb limit (it changed by more than v_t dt).
      const double moved = std::hypot(spring[l].x - before.x, spring[l].y - before.y, spring[l].z - before.z);
      (moved > 2.0 * 1.25e-6 * std::sqrt(dot(v[l], v[l])) + 1e-18 ? sliding : sticking)++;
    }
  }
  EXPECT_GT(sliding, 100) << "the test must cover the Coulomb limit";
  EXPECT_GT(sticking, 100) << "the test must cover sticking contacts";
}

TEST(Lanes, FourContactsAtOnceGiveTheBitsOfOneAtATime) {
  expectLanesGiveTheBitsOfOneAtATime<HertzMindlinTsujiLaw>(ContactMaterial{});  // the paper's material
}

TEST(Lanes, LinearLawFourAtOnceGivesTheBitsOfOneAtATime) {
  ContactMaterial mat;
  mat.law = findContactLaw("linear_spring_dashpot", "test");
  mat.alphaN = 2.0 * contact::linearDampingRatio(0.9);
  expectLanesGiveTheBitsOfOneAtATime<LinearSpringDashpotLaw>(mat);
  // Its per-pair stiffness (a fifth root, lane by lane) of four different pairs, as polydisperse
  // beds compute it in the kernel.
  const Double4 Rstar{0.25e-3, 0.3e-3, 0.31e-3, 0.4e-3}, mStar{2e-7, 4.07e-7, 4.5e-7, 9e-7};
  const auto k4 = LinearSpringDashpotLaw::pairConstants(mat, 6.7e7, 1.35e7, Rstar, mStar);
  for (int l = 0; l < 4; ++l) {
    const PairConstants k = LinearSpringDashpotLaw::pairConstants(mat, 6.7e7, 1.35e7, Rstar[l], mStar[l]);
    EXPECT_EQ(bits(k4.kn[l]), bits(k.kn));
    EXPECT_EQ(bits(k4.sqrtMkn[l]), bits(k.sqrtMkn));
    EXPECT_EQ(bits(k4.kt[l]), bits(k.kt));
    EXPECT_EQ(bits(k4.sqrtMkt[l]), bits(k.sqrtMkt));
  }
}

}  // namespace
}  // namespace fbmr::dem
