// State validation at the door (simulate/dem/state_validation.h): every bad value is refused with
// one InputError naming the file, the dataset, the particle and the value; a good state passes.
#include "simulate/dem/state_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"

namespace fbmr::dem {
namespace {

// Three particles of radius 0.5 mm well inside a tube of radius 5 mm and height 30 mm.
ParticleState threeParticles() {
  ParticleState s;
  s.initialise({5e-4, 5e-4, 5e-4}, 900.0);
  for (std::size_t i = 0; i < 3; ++i) {
    s.position.x[i] = 1e-3 * static_cast<double>(i);
    s.position.z[i] = 2e-3;
  }
  return s;
}

const StateBounds c_tube{5e-3, 0.03};

std::string messageOf(const ParticleState& s) {
  try {
    validateParticleState(s, "bed.h5", c_stateFileDatasets, c_tube);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StateValidation, GoodStatePasses) { EXPECT_EQ(messageOf(threeParticles()), ""); }

TEST(StateValidation, NanCoordinateNamesFileDatasetParticleAndValue) {
  ParticleState s = threeParticles();
  s.position.y[1] = std::nan("");
  EXPECT_EQ(messageOf(s), "bed.h5: /state/position: particle 1 (row 1) has y = nan (not finite)");
}

TEST(StateValidation, HugeCoordinateIsOutsideTheDomain) {
  ParticleState s = threeParticles();
  s.position.x[2] = 1e300;
  const std::string m = messageOf(s);
  EXPECT_NE(m.find("bed.h5: /state/position: particle 2 (row 2) at (1e+300, 0, 0.002) m is outside"), std::string::npos)
      << m;
}

TEST(StateValidation, DomainBoundIsTheEscapeBound) {
  // Centre 5.4 mm from the axis of a 5 mm tube, radius 0.5 mm: overlaps the wall, still inside
  // (x^2 + y^2 < (R + r)^2); 5.6 mm is beyond, as is a centre 0.6 mm below the plate.
  ParticleState s = threeParticles();
  s.position.x[0] = 5.4e-3;
  EXPECT_EQ(messageOf(s), "");
  s.position.x[0] = 5.6e-3;
  EXPECT_NE(messageOf(s).find("particle 0 (row 0)"), std::string::npos);
  s = threeParticles();
  s.position.z[1] = -6e-4;
  EXPECT_NE(messageOf(s).find("particle 1 (row 1)"), std::string::npos);
  s.position.z[1] = 0.03 + 6e-4;
  EXPECT_NE(messageOf(s).find("outside the domain"), std::string::npos);
}

TEST(StateValidation, NonPositiveOrInfiniteRadiusIsRefused) {
  for (double r : {0.0, -1e-4, std::numeric_limits<double>::infinity()}) {
    ParticleState s = threeParticles();
    s.radius[2] = r;
    EXPECT_NE(messageOf(s).find("bed.h5: /particles/radius: particle 2 (row 2) has radius"), std::string::npos) << r;
  }
}

TEST(StateValidation, VelocitiesMustBeFiniteAndRowsNameTheirIds) {
  ParticleState s = threeParticles();
  s.id = {2, 0, 1};  // row 0 holds particle 2
  s.velocity.z[0] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(messageOf(s), "bed.h5: /state/velocity: particle 2 (row 0) has z = -inf (not finite)");
}

}  // namespace
}  // namespace fbmr::dem
