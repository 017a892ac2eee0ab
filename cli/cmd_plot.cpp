// duet plot DIR: PNG figures through gnuplot for a trial, sweep or protocol folder (plot.h),
// written into DIR, or with --out into a folder of their own under the --out rule.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "progress.h"
#include "duet/experiments/plot.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"

namespace duet::cli {

namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  std::string dir, out;
  bool force = false;
};

/// The figures of `o.dir` drawn into the folder `o.out`: the plotter reads DIR's top-level
/// files through links in the new folder, which are removed afterwards (only figures stay).
std::vector<std::string> plotInto(const PlotOptions& o) {
  experiments::detectPlotKind(o.dir);  // DIR's own error before anything is made
  std::error_code ec;
  if (fs::exists(o.out, ec) && fs::equivalent(o.dir, o.out, ec))
    failInput("--out", "'" + o.out + "' is DIR itself (give another folder, or no --out)");
  experiments::requireOutputFolder(o.out, o.force);
  std::vector<std::string> names;
  experiments::replaceFolder(o.out, o.force, [&](const std::string& tmp) {
    std::vector<fs::path> links;
    for (const auto& e : fs::directory_iterator(o.dir))
      if (e.is_regular_file()) {
        links.push_back(fs::path(tmp) / e.path().filename());
        fs::create_symlink(fs::absolute(e.path()), links.back());
      }
    for (const auto& png : experiments::plotDirectory(tmp)) names.push_back(fs::path(png).filename().string());
    for (const auto& l : links) fs::remove(l);
  });
  std::vector<std::string> paths;
  for (const auto& n : names) paths.push_back((fs::path(o.out) / n).string());
  return paths;
}

}  // namespace

void addPlotCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "PNG plots (gnuplot) for a trial, sweep or protocol folder");
  cmd->add_option("DIR", o->dir, "a folder written by duet trial, sweep or protocol")->required();
  cmd->add_option("--out", o->out, "write the figures into this folder instead of DIR (absent or empty, or --force)");
  cmd->add_flag("--force", o->force, "replace a non-empty --out folder (no figure of an earlier plot stays)");
  commands.push_back({cmd, [o] {
    if (o->force && o->out.empty()) failInput("--force", "needs --out (without it the figures go into DIR)");
    const auto pngs = o->out.empty() ? experiments::plotDirectory(o->dir) : plotInto(*o);
    for (const auto& png : pngs) info() << png << "\n";
    return 0;
  }});
}

}  // namespace duet::cli
