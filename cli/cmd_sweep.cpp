// duet sweep: a grid over configuration keys, parallel, resumable, shardable (experiments/sweep.h).
#include <iostream>

#include "progress.h"
#include "command.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"

namespace duet::cli {

void addSweepCommand(CLI::App& app, CommandList& commands) {
  struct Options {
    std::string signals, config, shard = "0/1", out, urdf = robot::defaultRobotUrdf(), mass_model = "paper";
    std::vector<std::string> grid, sets;
    int jobs = 1;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sweep", "a parameter sweep over configuration keys (parallel, resumable)");
  cmd->add_option("--signals", o->signals, "NS, or HW, HD, TR, SC, SD joined by +")->required();
  cmd->add_option("--grid", o->grid, "KEY=LO:HI:N (repeatable): N values from LO to HI")->required();
  cmd->add_option("--config", o->config, "YAML file of configuration keys");
  cmd->add_option("--set", o->sets, "KEY=VALUE (repeatable), fixed for every point");
  cmd->add_option("--jobs", o->jobs, "points run at once (child processes)")->capture_default_str();
  cmd->add_option("--shard", o->shard, "I/N: run only the points with index % N == I (0 <= I < N)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory (rerun to resume)")->required();
  cmd->add_option("--urdf", o->urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o->mass_model, "paper (76 kg) or urdf (68.63 kg)")->capture_default_str();
  commands.push_back({cmd, [o] {
    experiments::SweepSpec spec;
    spec.signals = o->signals;
    for (const auto& g : o->grid) spec.grid.push_back(experiments::parseGridAxis(g));
    spec.config_file = o->config;
    spec.sets = o->sets;
    spec.jobs = o->jobs;
    spec.shard = experiments::parseShard(o->shard);
    spec.out = o->out;
    auto model = robot::RobotModel::load(o->urdf, robot::parseMassModel(o->mass_model));
    ProgressLine progress("sweep:");
    const auto rep = experiments::runSweep(model, spec, [&](int done, int total, int running) {
      progress.updateCount(done, total, running, "to run done");
    });
    progress.finishCount("to run done");
    std::cout << "sweep: " << rep.total << " points, " << rep.in_shard << " in shard " << spec.shard.index << "/"
              << spec.shard.count << ", " << rep.skipped << " already done, " << rep.ran << " run, " << rep.failed
              << " failed; " << rep.finished << "/" << rep.total << " finished in " << spec.out << "/sweep.csv\n";
    return rep.failed ? 1 : 0;
  }});
}

}  // namespace duet::cli
