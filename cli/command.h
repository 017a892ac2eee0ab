#pragma once
// A subcommand defined in its own source file: each cmd_*.cpp adds its CLI11 subcommand to the
// app and returns how to run it. main.cpp calls every add*Command and runs the one given.
// run() returns the exit code; it may throw duet::InputError (exit 2) or std::exception (1).

#include <CLI/CLI.hpp>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace duet::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using CommandList = std::vector<Command>;

void addSweepCommand(CLI::App& app, CommandList& commands);     // cmd_sweep.cpp
void addProtocolCommand(CLI::App& app, CommandList& commands);  // cmd_protocol.cpp
void addPlotCommand(CLI::App& app, CommandList& commands);      // cmd_plot.cpp
void addReportCommand(CLI::App& app, CommandList& commands);    // cmd_report.cpp
void addConfigCommand(CLI::App& app, CommandList& commands);    // cmd_config.cpp
void addStatusCommand(CLI::App& app, CommandList& commands);    // cmd_status.cpp

/// Runs the study's analyses on a protocol folder (cmd_report.cpp): writes DIR/report.md and
/// prints its path. @throws duet::InputError (the analysis's one-line message: exit 2) or
/// std::runtime_error (no interpreter, or the analysis failed).
int runAnalysisReport(const std::string& dir);

struct ModelOptions;                                                                   // model_options.h
void addWalkCommand(CLI::App& app, CommandList& list, ModelOptions& model_options);  // cmd_walk.cpp
void addRenderCommand(CLI::App& app, CommandList& list);  // cmd_render.cpp
/// duet bench's rendering figures (cmd_render.cpp): a robot-alone trial drawn at 1280x720, 30 fps.
void printRenderBench(std::ostream& out, double duration_s);

}  // namespace duet::cli
