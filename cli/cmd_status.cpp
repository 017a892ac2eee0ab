// duet status DIR: what became of each point of a sweep folder or each distinct trial of a
// protocol folder (experiments/slurm.h): finished, running (a temporary whose process or Slurm
// job is alive) or missing.
#include <iostream>

#include "command.h"
#include "duet/experiments/slurm.h"

namespace duet::cli {

void addStatusCommand(CLI::App& app, CommandList& commands) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("status", "finished, running and missing points of a sweep or protocol folder");
  cmd->add_option("DIR", *dir, "the sweep's or protocol's --out folder")->required();
  commands.push_back({cmd, [dir] {
    using State = experiments::UnitStatus::State;
    const auto st = experiments::folderStatus(*dir);
    const std::string what = st.kind == "sweep" ? "points" : "distinct trials";
    std::cout << st.kind << " " << *dir << ": " << st.units.size() << " " << what << ", " << st.count(State::finished)
              << " finished, " << st.count(State::running) << " running, " << st.count(State::missing)
              << " missing\n";
    for (const auto& u : st.units)
      if (u.state == State::running) std::cout << "running " << u.name << " (" << u.owner << ")\n";
    for (const auto& u : st.units)
      if (u.state == State::missing) std::cout << "missing " << u.name << "\n";
    return 0;
  }});
}

}  // namespace duet::cli
