// libFuzzer harness: a `duet walk --footsteps` file -> readFootstepFile -> FootstepPlan (its
// feasibility checks) -> the plan's references sampled over its duration.
#include "duet/experiments/config.h"
#include "duet/robot/footsteps.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet;
  const std::string file = fuzz::scratchFile(fuzz::asText(data, size), ".yaml");
  DUET_FUZZ_EXPECT_INPUT_ERROR({
    const auto steps = experiments::readFootstepFile(file);
    const robot::FootPose left{Eigen::Vector2d(0, robot::kHipHalfSpacing_m), 0};
    const robot::FootPose right{Eigen::Vector2d(0, -robot::kHipHalfSpacing_m), 0};
    const robot::FootstepPlan plan(left, right, steps);
    // A bounded number of samples whatever the plan's length (the fuzzer's 2 s budget).
    const double end = plan.endTime();
    for (int i = 0; i <= 200; ++i) (void)plan.zmpReference(end * i / 200);
  });
  return 0;
}
