#pragma once
// The analysis package (python/duet_analysis) run as a child process: `python3 -m MODULE ARGS`
// through posix_spawn with an argument vector (no shell sees a path), the package on PYTHONPATH
// and matplotlib's file-only backend. `duet report` and `duet plot` use it. The interpreter and
// the package's directories are fixed when duet is configured (cli/CMakeLists.txt).
#include <string>
#include <vector>

namespace duet::cli {

/// What the child wrote on standard output (its standard error is forwarded, see below).
struct PythonModuleOutput {
  std::string out;
};

/// Runs `python3 -m duet_analysis.<module> <args...>` and waits for it. Exit 0: returns its
/// standard output, after writing its standard error (warnings) to ours. Exit 2 (the package's
/// bad-input exit): @throws duet::InputError with the child's last stderr line, its
/// "duet_analysis.<module>: " prefix replaced by "<command>: ". Any other exit, a signal, no
/// interpreter configured or no package found: @throws std::runtime_error (stderr forwarded).
PythonModuleOutput runAnalysisModule(const std::string& command, const std::string& module,
                                     const std::vector<std::string>& args);

}  // namespace duet::cli
