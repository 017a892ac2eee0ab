// duet sweep: a grid over configuration keys, parallel, resumable, shardable (experiments/sweep.h),
// locally or as a Slurm job array (--slurm, slurm_options.h).
#include <algorithm>
#include <iostream>

#include "progress.h"
#include "command.h"
#include "slurm_options.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"

namespace duet::cli {

namespace {

struct Options {
  std::string signals, config, shard = "0/1", out, urdf = robot::defaultRobotUrdf(), mass_model = "paper";
  std::vector<std::string> grid, sets;
  int jobs = 1;
  bool merge = false;
};

/// The sweep's own options as the jobs give them (absolute paths): everything but where and how
/// it runs.
std::vector<std::string> sweepCommand(const Options& o) {
  std::vector<std::string> a = {selfExecutable(), "sweep", "--signals", o.signals};
  for (const auto& g : o.grid) a.insert(a.end(), {"--grid", g});
  if (!o.config.empty()) a.insert(a.end(), {"--config", absolutePath(o.config)});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"--urdf", absolutePath(o.urdf), "--mass-model", o.mass_model, "--out", absolutePath(o.out)});
  return a;
}

/// Prints a line per missing point; 1 while any is.
int reportMissing(const experiments::SweepReport& rep) {
  for (const auto& name : rep.missing) std::cout << "missing " << name << "\n";
  return rep.missing.empty() ? 0 : 1;
}

}  // namespace

void addSweepCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<Options>();
  auto s = std::make_shared<SlurmCliOptions>();
  auto* cmd = app.add_subcommand("sweep", "a parameter sweep over configuration keys (parallel, resumable)");
  cmd->add_option("--signals", o->signals, "NS, or HW, HD, TR, SC, SD joined by +")->required();
  cmd->add_option("--grid", o->grid, "KEY=LO:HI:N (repeatable): N values from LO to HI")->required();
  cmd->add_option("--config", o->config, "YAML file of configuration keys");
  cmd->add_option("--set", o->sets, "KEY=VALUE (repeatable), fixed for every point");
  cmd->add_option("--jobs", o->jobs, "points run at once (child processes)")->capture_default_str();
  cmd->add_option("--shard", o->shard, "I/N: run only the points with index % N == I (0 <= I < N)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory (rerun to resume)")->required();
  cmd->add_flag("--merge", o->merge, "run nothing: sweep.csv from the finished points, a line per missing one");
  cmd->add_option("--urdf", o->urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o->mass_model, "paper (76 kg) or urdf (68.63 kg)")->capture_default_str();
  addSlurmOptions(cmd, s);
  commands.push_back({cmd, [o, s] {
    if (s->slurm) experiments::requireSbatch();
    experiments::SweepSpec spec;
    spec.signals = o->signals;
    for (const auto& g : o->grid) spec.grid.push_back(experiments::parseGridAxis(g));
    spec.config_file = o->config;
    spec.sets = o->sets;
    spec.jobs = o->jobs;
    spec.shard = experiments::parseShard(o->shard);
    spec.out = o->out;
    spec.merge_only = o->merge;
    auto model = robot::RobotModel::load(o->urdf, robot::parseMassModel(o->mass_model));
    const auto run = [&] {
      ProgressLine progress("sweep:", !spec.merge_only);
      const auto rep = experiments::runSweep(model, spec, [&](int done, int total, int running) {
        progress.updateCount(done, total, running, "to run done");
      });
      if (spec.merge_only) {
        std::cout << "sweep: " << rep.finished << "/" << rep.total << " finished in " << spec.out << "/sweep.csv\n";
        return reportMissing(rep);
      }
      progress.finishCount("to run done");
      std::cout << "sweep: " << rep.total << " points, " << rep.in_shard << " in shard " << spec.shard.index << "/"
                << spec.shard.count << ", " << rep.skipped << " already done, " << rep.ran << " run, " << rep.failed
                << " failed; " << rep.finished << "/" << rep.total << " finished in " << spec.out << "/sweep.csv\n";
      return rep.failed ? 1 : 0;
    };
    if (!s->slurm) return run();
    if (o->shard != "0/1" || o->merge) failInput("--slurm", "the array makes its own shards and merge: drop --shard and --merge");
    s->options.validate();
    const auto points = experiments::prepareSweep(spec);
    experiments::SlurmWork work;
    work.kind = "sweep";
    work.dir = absolutePath(o->out);
    work.shard_command = sweepCommand(*o);
    work.shard_command.insert(work.shard_command.end(), {"--jobs", "1"});
    work.merge_command = sweepCommand(*o);
    work.merge_command.push_back("--merge");
    for (const auto& pt : points) work.longest_trial_s = std::max(work.longest_trial_s, pt.params.duration_s);
    spec.merge_only = true;
    return submitAndReport(work, s->options, run);
  }});
}

}  // namespace duet::cli
