// Frame and mr message values (common/snapshot_values.h): one ProtocolError naming the origin,
// topic, sequence, particle and value for each kind of bad value; a good message passes.
#include "common/snapshot_values.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/errors.h"

namespace fbmr {
namespace {

struct Frame {
  std::vector<double> position{0.0, 0.0, 1e-3, 1e-3, 0.0, 2e-3};
  std::vector<double> velocity{0.0, 0.0, 0.1, 0.0, 0.0, 0.1};
  std::vector<double> radius{6e-4, 6e-4};
  SnapshotView view() const {
    SnapshotView v;
    v.header.topic = static_cast<std::uint16_t>(Topic::frame);
    v.header.sequence = 7;
    v.position = position;
    v.velocity = velocity;
    v.radius = radius;
    return v;
  }
};

std::string messageOf(const Frame& f) {
  try {
    checkSnapshotValues(f.view(), "run.h5");
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(SnapshotValues, GoodFramePasses) { EXPECT_EQ(messageOf(Frame{}), ""); }

TEST(SnapshotValues, NanPositionNamesTheMessageAndParticle) {
  Frame f;
  f.position[5] = std::nan("");
  EXPECT_EQ(messageOf(f), "run.h5: frame #7: particle 1 has position z = nan (not finite)");
}

TEST(SnapshotValues, InfiniteVelocityIsRefused) {
  Frame f;
  f.velocity[0] = INFINITY;
  EXPECT_EQ(messageOf(f), "run.h5: frame #7: particle 0 has velocity x = inf (not finite)");
}

TEST(SnapshotValues, ZeroOrNegativeRadiusIsRefused) {
  for (double r : {0.0, -6e-4, std::nan("")}) {
    Frame f;
    f.radius[1] = r;
    EXPECT_NE(messageOf(f).find("run.h5: frame #7: particle 1 has radius"), std::string::npos) << r;
  }
}

TEST(SnapshotValues, MrSampleWithoutVelocitiesIsCheckedOnItsPositions) {
  Frame f;
  f.velocity.clear();
  f.radius.clear();
  SnapshotView v = f.view();
  v.header.topic = static_cast<std::uint16_t>(Topic::mr);
  EXPECT_NO_THROW(checkSnapshotValues(v, "ipc:///tmp/s"));
  f.position[0] = -INFINITY;
  v.position = f.position;
  EXPECT_THROW(checkSnapshotValues(v, "ipc:///tmp/s"), ProtocolError);
}

}  // namespace
}  // namespace fbmr
