// libFuzzer harness: `duet sweep --grid KEY=LO:HI:N` and `--shard I/N`, one spec a line (each
// line is tried as both), and the grid's values as the sweep hands them to the configuration.
#include "duet/experiments/sweep.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet;
  for (const std::string& line : fuzz::lines(fuzz::asText(data, size))) {
    DUET_FUZZ_EXPECT_INPUT_ERROR({
      const experiments::GridAxis axis = experiments::parseGridAxis(line);
      (void)axis.values();
    });
    DUET_FUZZ_EXPECT_INPUT_ERROR((void)experiments::parseShard(line));
  }
  return 0;
}
