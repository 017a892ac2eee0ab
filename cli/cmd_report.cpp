// duet report DIR: the study's analyses (python/duet_analysis, python/README.md) on a protocol
// folder, run as `python3 -m duet_analysis.report -- DIR` in a child process (python_child.h).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "python_child.h"
#include "duet/input_error.h"

namespace duet::cli {

namespace fs = std::filesystem;

int runAnalysisReport(const std::string& dir) {
  if (!fs::is_directory(dir)) failInput("DIR", "'" + dir + "' is not a directory");
  runAnalysisModule("report", "report", {"--", dir});  // its stdout (one "wrote" line) is ours below
  std::cout << "report: " << (fs::path(dir) / "report.md").string() << "\n";
  return 0;
}

void addReportCommand(CLI::App& app, CommandList& commands) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("report", "the study's analyses of a protocol folder: DIR/report.md (python/README.md)");
  cmd->add_option("DIR", *dir, "a `duet protocol --out` folder")->required();
  commands.push_back({cmd, [dir] { return runAnalysisReport(*dir); }});
}

}  // namespace duet::cli
