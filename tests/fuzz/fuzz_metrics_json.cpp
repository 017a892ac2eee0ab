// libFuzzer harness: a sweep point's metrics.json as sweep.csv's rebuild reads it
// (readPointMetrics).
#include "duet/experiments/sweep.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet;
  const std::string file = fuzz::scratchFile(fuzz::asText(data, size), "-metrics.json");
  DUET_FUZZ_EXPECT_INPUT_ERROR((void)experiments::readPointMetrics(file));
  return 0;
}
