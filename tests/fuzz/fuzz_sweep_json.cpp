// libFuzzer harness: a sweep folder's sweep.json as a rerun reads it (readSweepDefinition),
// compared with a definition as runSweep does.
#include "duet/experiments/sweep.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet;
  const std::string file = fuzz::scratchFile(fuzz::asText(data, size), "-sweep.json");
  static const nlohmann::json definition = {{"signals", "HW+SC"}, {"points", 2}};
  DUET_FUZZ_EXPECT_INPUT_ERROR((void)(experiments::readSweepDefinition(file) == definition));
  return 0;
}
