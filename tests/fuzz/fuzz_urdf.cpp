// libFuzzer harness: URDF text -> UrdfModel::loadString -> buildMultibody (a Simbody system
// with a free root, as the robot and the follower are built).
#include <Simbody.h>

#include "duet/multibody/builder.h"
#include "duet/multibody/urdf_model.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet::multibody;
  const std::string xml = duet::fuzz::asText(data, size);
  DUET_FUZZ_EXPECT_INPUT_ERROR({
    const UrdfModel model = UrdfModel::loadString(xml, "fuzz.urdf");
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    const BuiltMultibody built = buildMultibody(model, matter);
    system.realizeTopology();
    SimTK::State s = system.getDefaultState();
    system.realize(s, SimTK::Stage::Position);
    (void)built;
  });
  return 0;
}
