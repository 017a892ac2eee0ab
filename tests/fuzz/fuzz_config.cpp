// libFuzzer harness: the trial's configuration as `duet trial` builds it (buildTrialParams):
// part 1 a YAML --config file, part 2 one --set KEY=VALUE a line, part 3 the --signals text
// (parts separated by lines "%%"; missing parts are empty, signals default HW+SC).
#include "duet/experiments/config.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace duet;
  const auto parts = fuzz::splitParts(fuzz::asText(data, size));
  const std::string yaml = parts[0];
  const std::vector<std::string> sets = parts.size() > 1 ? fuzz::lines(parts[1]) : std::vector<std::string>{};
  std::string signals = parts.size() > 2 ? parts[2] : "HW+SC";
  while (!signals.empty() && signals.back() == '\n') signals.pop_back();
  const std::string file = yaml.empty() ? "" : fuzz::scratchFile(yaml, ".yaml");
  DUET_FUZZ_EXPECT_INPUT_ERROR({
    const experiments::TrialParams p = experiments::buildTrialParams(signals, file, sets);
    (void)experiments::resolvedConfig(p);
  });
  return 0;
}
