// duet plot DIR: the figures of a trial, sweep or protocol folder (docs/figures.md) as PNG and
// PDF, each with the Python script that redraws it, drawn by `python3 -m duet_analysis.plot`
// (python/duet_analysis/plots.py) in a child process (python_child.h). They go into DIR, or with
// --out into a folder of their own under the --out rule (docs/outputs.md).
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "progress.h"
#include "python_child.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"

namespace duet::cli {

namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  std::string dir, out;
  bool force = false;
};

/// The child's stdout: one path a line.
std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// The figures of `o.dir` drawn into the folder `o.out` (made under a temporary name, then put in
/// place); the kept scripts name DIR relative to `o.out`, not to the temporary folder.
std::vector<std::string> plotInto(const PlotOptions& o) {
  std::error_code ec;
  if (fs::exists(o.out, ec) && fs::equivalent(o.dir, o.out, ec))
    failInput("--out", "'" + o.out + "' is DIR itself (give another folder, or no --out)");
  experiments::requireOutputFolder(o.out, o.force);
  const std::string data_rel = fs::absolute(o.dir).lexically_normal().lexically_relative(
      fs::absolute(o.out).lexically_normal()).string();
  std::vector<std::string> names;
  experiments::replaceFolder(o.out, o.force, [&](const std::string& tmp) {
    const auto r = runAnalysisModule("plot", "plot", {"--out", tmp, "--data-relative", data_rel, "--", o.dir});
    for (const auto& p : lines(r.out)) names.push_back(fs::path(p).filename().string());
  });
  std::vector<std::string> paths;
  for (const auto& n : names) paths.push_back((fs::path(o.out) / n).string());
  return paths;
}

}  // namespace

void addPlotCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "figures (PNG, PDF and the script that draws each) for a trial, sweep or protocol folder");
  cmd->add_option("DIR", o->dir, "a folder written by duet trial, sweep or protocol")->required();
  cmd->add_option("--out", o->out, "write the figures into this folder instead of DIR (absent or empty, or --force)");
  cmd->add_flag("--force", o->force, "replace a non-empty --out folder (no figure of an earlier plot stays)");
  commands.push_back({cmd, [o] {
    if (o->force && o->out.empty()) failInput("--force", "needs --out (without it the figures go into DIR)");
    // DIR's own error before anything is made (the kind of folder is the package's to judge).
    if (!fs::is_directory(o->dir)) failInput("DIR", "'" + o->dir + "' is not a directory");
    const auto paths = o->out.empty() ? lines(runAnalysisModule("plot", "plot", {"--", o->dir}).out) : plotInto(*o);
    for (const auto& p : paths) info() << p << "\n";
    return 0;
  }});
}

}  // namespace duet::cli
