// duet protocol: the study's 13 trials for a population of virtual participants (protocol.h),
// their answers (questionnaire.h), then the study's analyses (duet report) unless --no-report.
// Resumable and shardable like duet sweep; --slurm runs it as a job array (slurm_options.h).
#include <iostream>

#include "progress.h"
#include "command.h"
#include "slurm_options.h"
#include "duet/experiments/protocol.h"
#include "duet/input_error.h"

namespace duet::cli {

namespace {

struct Options {
  int participants = 22, jobs = 1;
  long long seed = 1;
  std::string config, partner = "human", out, urdf = robot::defaultRobotUrdf(), mass_model = "paper";
  std::string shard = "0/1";
  std::vector<std::string> sets;
  experiments::ResponseModelParams response;
  bool no_report = false, merge = false;
};

/// The protocol's own options as the jobs give them (absolute paths, exact numbers).
std::vector<std::string> protocolCommand(const Options& o) {
  const auto& r = o.response;
  std::vector<std::string> a = {selfExecutable(), "protocol", "--participants", std::to_string(o.participants),
                                "--seed", std::to_string(o.seed), "--partner", o.partner};
  if (!o.config.empty()) a.insert(a.end(), {"--config", absolutePath(o.config)});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"--acquiescence-sd", exactNumber(r.acquiescence_sd), "--scale-use-sd",
                     exactNumber(r.scale_use_log_sd), "--rating-noise", exactNumber(r.noise_sd),
                     "--expectation-weight", exactNumber(r.expectation_weight)});
  a.insert(a.end(), {"--urdf", absolutePath(o.urdf), "--mass-model", o.mass_model, "--out", absolutePath(o.out)});
  return a;
}

}  // namespace

void addProtocolCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<Options>();
  auto sl = std::make_shared<SlurmCliOptions>();
  auto* cmd = app.add_subcommand("protocol", "the study's 13 trials in 3 blocks for virtual participants");
  cmd->add_option("--participants", o->participants, "number of virtual participants")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the population, the trial orders, the followers and the answers")
      ->capture_default_str();
  cmd->add_option("--config", o->config, "YAML file of configuration keys (every trial)");
  cmd->add_option("--set", o->sets, "KEY=VALUE (repeatable), every trial");
  cmd->add_option("--partner", o->partner, "human: each participant's own follower (the questionnaire needs it)")
      ->capture_default_str();
  cmd->add_option("--acquiescence-sd", o->response.acquiescence_sd, "SD of each participant's answer shift, scale points")
      ->capture_default_str();
  cmd->add_option("--scale-use-sd", o->response.scale_use_log_sd, "SD of the log of each participant's scale use")
      ->capture_default_str();
  cmd->add_option("--rating-noise", o->response.noise_sd, "SD of a rating's noise, scale points")->capture_default_str();
  cmd->add_option("--expectation-weight", o->response.expectation_weight,
                  "weight of the session's comfort against the expected in the general comfort after, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "trials run at once (child processes)")->capture_default_str();
  cmd->add_option("--shard", o->shard, "I/N: run only the distinct trials with index % N == I (0 <= I < N)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory (rerun to resume; the tables when every trial is done)")
      ->required();
  cmd->add_flag("--merge", o->merge, "run nothing: the tables from the finished trials, a line per missing one");
  cmd->add_flag("--no-report", o->no_report, "do not run the analyses (duet report) at the end");
  cmd->add_option("--urdf", o->urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o->mass_model, "paper (76 kg) or urdf (68.63 kg)")->capture_default_str();
  addSlurmOptions(cmd, sl);
  commands.push_back({cmd, [o, sl] {
    if (sl->slurm) experiments::requireSbatch();
    experiments::ProtocolSpec spec;
    if (o->seed < 0) failInput("--seed", std::to_string(o->seed) + " must be >= 0");
    if (o->jobs < 1) failInput("--jobs", std::to_string(o->jobs) + " must be >= 1");
    if (o->partner != "human")
      failInput("--partner", "'" + o->partner + "': the questionnaire needs the follower (human); without one "
                "there is no comfort or confidence to answer from");
    spec.participants = o->participants;
    spec.seed = std::uint64_t(o->seed);
    spec.config_file = o->config;
    spec.sets = o->sets;
    spec.response = o->response;
    spec.jobs = o->jobs;
    spec.shard = experiments::parseShard(o->shard);
    spec.merge_only = o->merge;
    spec.out = o->out;
    auto model = robot::RobotModel::load(o->urdf, robot::parseMassModel(o->mass_model));
    const auto run = [&] {
      ProgressLine progress("protocol:", !spec.merge_only);
      const auto res = experiments::runProtocol(model, spec, [&](int done, int total, int running) {
        progress.updateCount(done, total, running, "trials simulated");
      });
      if (!spec.merge_only) progress.finishCount("trials simulated");
      if (!res.complete()) {
        std::cout << "protocol: ";
        if (!spec.merge_only)
          std::cout << "shard " << spec.shard.index << "/" << spec.shard.count << ": " << res.in_shard << " of "
                    << res.runs << " distinct trials, " << res.skipped << " already done, " << res.ran << " run; ";
        std::cout << res.runs - int(res.missing.size()) << "/" << res.runs << " finished, the tables when all are\n";
        if (!spec.merge_only) return 0;
        for (const auto& name : res.missing) std::cout << "missing " << name << "\n";
        return 1;
      }
      std::cout << "protocol: " << res.participants.size() << " participants x 13 trials, " << res.runs
                << " distinct trials (" << res.ran << " run now); " << spec.out
                << "/{trials,signals,participants}.csv\n";
      for (const auto& s : res.signals)
        std::cout << "  " << s.signals << ": comfort " << s.comfort_mean << " (" << s.comfort_sd << "), confidence "
                  << s.confidence_mean << " (" << s.confidence_sd << "), P " << s.P << "\n";
      // A shard's tables are the whole protocol's only when it finished the last run; the merge
      // (or an unsharded run) writes the report.
      return o->no_report || (spec.shard.count > 1 && !spec.merge_only) ? 0 : runAnalysisReport(spec.out);
    };
    if (!sl->slurm) return run();
    if (o->shard != "0/1" || o->merge) failInput("--slurm", "the array makes its own shards and merge: drop --shard and --merge");
    sl->options.validate();
    const auto prepared = experiments::prepareProtocol(spec);
    experiments::SlurmWork work;
    work.kind = "protocol";
    work.dir = absolutePath(o->out);
    work.shard_command = protocolCommand(*o);
    work.shard_command.insert(work.shard_command.end(), {"--jobs", "1", "--no-report"});
    work.merge_command = protocolCommand(*o);
    work.merge_command.push_back("--merge");
    if (o->no_report) work.merge_command.push_back("--no-report");
    work.longest_trial_s = prepared.longest_trial_s;
    spec.merge_only = true;
    return submitAndReport(work, sl->options, run);
  }});
}

}  // namespace duet::cli
