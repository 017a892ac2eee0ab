// duet status and what it needs from Slurm (slurm.h): a folder's units from its definition,
// whether a job is still active, running Slurm's clients.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "duet/experiments/slurm.h"
#include "duet/experiments/sweep.h"
#include "duet/input_error.h"
#include "duet/io.h"
#include "slurm_process.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace slurm_detail {

Captured capture(const std::vector<std::string>& argv) {
  Captured c;
  if (argv.empty() || findOnPath(argv[0]).empty()) return c.code = 127, c;
  char err_name[] = "/tmp/duet_slurm_err_XXXXXX";
  const int err_fd = mkstemp(err_name);
  int out_pipe[2];
  if (err_fd < 0 || pipe(out_pipe) != 0) throw std::runtime_error("cannot run " + argv[0] + ": no pipe");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot run " + argv[0] + ": fork failed");
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDONLY);
    dup2(null_fd, 0);
    dup2(out_pipe[1], 1);
    dup2(err_fd, 2);
    close(out_pipe[0]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  char buf[4096];
  for (ssize_t n; (n = read(out_pipe[0], buf, sizeof buf)) > 0;) c.out.append(buf, std::size_t(n));
  close(out_pipe[0]);
  int ws = 0;
  while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
  }
  c.code = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
  close(err_fd);
  c.err = readFile(err_name);
  unlink(err_name);
  return c;
}

bool jobStateEnded(const std::string& state) {
  static const std::set<std::string> ended = {"BOOT_FAIL", "CANCELLED", "COMPLETED", "DEADLINE", "FAILED",
                                              "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT", "SPECIAL_EXIT"};
  return ended.count(state) > 0;
}

std::string firstLine(const std::string& text) {
  const auto nl = text.find('\n');
  return nl == std::string::npos ? text : text.substr(0, nl);
}

}  // namespace slurm_detail

std::string findOnPath(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string d;
  while (std::getline(ss, d, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / program;
    if (access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return "";
}

void requireSbatch() {
  if (findOnPath("sbatch").empty())
    throw InputError("--slurm: sbatch is not on PATH (run on a Slurm login node, or without --slurm)");
}

std::optional<bool> slurmJobActive(const std::string& job) {
  const auto c = slurm_detail::capture({"squeue", "-h", "-j", job, "-o", "%T"});
  if (c.code == 127) return std::nullopt;
  if (c.code != 0) {
    // A job that ended and left the controller's memory: "Invalid job id specified".
    if (c.err.find("Invalid job id") != std::string::npos) return false;
    return std::nullopt;
  }
  std::stringstream ss(c.out);
  std::string state;
  while (ss >> state)
    if (!slurm_detail::jobStateEnded(state)) return true;
  return false;
}

int FolderStatus::count(UnitStatus::State s) const {
  int n = 0;
  for (const auto& u : units) n += u.state == s;
  return n;
}

namespace {

nlohmann::json readDefinition(const fs::path& file) {
  try {
    return nlohmann::json::parse(readFile(file));
  } catch (const std::exception&) {
    throw InputError("status: '" + file.string() + "' is not a duet definition");
  }
}

/// The units of a sweep: the grid's product, named as expandSweep names them.
std::vector<UnitStatus> sweepUnits(const fs::path& dir, const nlohmann::json& def) {
  std::size_t total = 1;
  try {
    for (const auto& axis : def.at("grid")) total *= axis.at("values").size();
  } catch (const nlohmann::json::exception&) {
    throw InputError("status: '" + (dir / "sweep.json").string() + "' has no grid");
  }
  std::vector<UnitStatus> units;
  for (std::size_t i = 0; i < total; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "point_%04zu", i);
    units.push_back({int(i), name, (dir / name).string(), UnitStatus::State::missing, ""});
  }
  return units;
}

std::vector<UnitStatus> protocolUnits(const fs::path& dir, const nlohmann::json& def) {
  if (!def.contains("run_names") || !def["run_names"].is_array())
    throw InputError("status: '" + (dir / "protocol.json").string() + "' has no run_names");
  std::vector<UnitStatus> units;
  int i = 0;
  for (const auto& n : def["run_names"]) {
    const std::string name = n.get<std::string>();
    units.push_back({i++, name, (dir / "runs" / name).string(), UnitStatus::State::missing, ""});
  }
  return units;
}

}  // namespace

FolderStatus folderStatus(const std::string& dir_name) {
  const fs::path dir(dir_name);
  FolderStatus st;
  st.dir = dir_name;
  if (fs::exists(dir / "sweep.json")) {
    st.kind = "sweep";
    st.units = sweepUnits(dir, readDefinition(dir / "sweep.json"));
  } else if (fs::exists(dir / "protocol.json")) {
    st.kind = "protocol";
    st.units = protocolUnits(dir, readDefinition(dir / "protocol.json"));
  } else {
    throw InputError("status: '" + dir_name + "' is not a sweep or protocol folder (no sweep.json or protocol.json)");
  }
  // Live temporaries by what they become, from each folder that holds units.
  std::map<std::string, std::string> running;
  std::set<fs::path> parents;
  for (const auto& u : st.units) parents.insert(fs::path(u.folder).parent_path());
  for (const auto& p : parents) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      const auto owner = parseTemporaryName(e.path().filename().string());
      if (owner && temporaryOwnerAlive(*owner)) running[(p / owner->target).string()] = owner->describe();
    }
  }
  for (auto& u : st.units) {
    if (fs::exists(fs::path(u.folder) / "metrics.json")) {
      u.state = UnitStatus::State::finished;
    } else if (const auto it = running.find(u.folder); it != running.end()) {
      u.state = UnitStatus::State::running;
      u.owner = it->second;
    }
  }
  return st;
}

}  // namespace duet::experiments
