// duet protocol: the study's 13 trials for a population of virtual participants (protocol.h),
// their answers (questionnaire.h), then the study's analyses (duet report) unless --no-report.
#include <iostream>

#include "progress.h"
#include "command.h"
#include "duet/experiments/protocol.h"
#include "duet/input_error.h"

namespace duet::cli {

void addProtocolCommand(CLI::App& app, CommandList& commands) {
  struct Options {
    int participants = 22, jobs = 1;
    long long seed = 1;
    std::string config, partner = "human", out, urdf = robot::defaultRobotUrdf(), mass_model = "paper";
    std::vector<std::string> sets;
    experiments::ResponseModelParams response;
    bool no_report = false;
  };
  auto o = std::make_shared<Options>();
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
  cmd->add_option("--out", o->out, "output directory (must not exist; appears when complete)")->required();
  cmd->add_flag("--no-report", o->no_report, "do not run the analyses (duet report) at the end");
  cmd->add_option("--urdf", o->urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o->mass_model, "paper (76 kg) or urdf (68.63 kg)")->capture_default_str();
  commands.push_back({cmd, [o] {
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
    spec.out = o->out;
    auto model = robot::RobotModel::load(o->urdf, robot::parseMassModel(o->mass_model));
    ProgressLine progress("protocol:");
    const auto res = experiments::runProtocol(model, spec, [&](int done, int total, int running) {
      progress.updateCount(done, total, running, "trials simulated");
    });
    progress.finishCount("trials simulated");
    std::cout << "protocol: " << res.participants.size() << " participants x 13 trials, " << res.runs
              << " distinct trials simulated; " << spec.out << "/{trials,signals,participants}.csv\n";
    for (const auto& s : res.signals)
      std::cout << "  " << s.signals << ": comfort " << s.comfort_mean << " (" << s.comfort_sd << "), confidence "
                << s.confidence_mean << " (" << s.confidence_sd << "), P " << s.P << "\n";
    return o->no_report ? 0 : runAnalysisReport(spec.out);
  }});
}

}  // namespace duet::cli
