#pragma once
// The command line of each process of one run, as the launcher starts it on
// localhost and as `actformer_launch --only NAME` execs it in a container:
// agents (agent_1 .. agent_<cars-1>; none in single mode), then the ego,
// then the world, which waits for the others' readers before frame 0.

#include <string>
#include <vector>

#include "common/core/status.h"
#include "sim_harness/launcher/launcher.h"

namespace actformer::launcher {

struct Command {
  std::string name;               // world, ego or agent_K
  std::vector<std::string> args;  // args[0] is the executable
};

// Every child's command; `scenario_path` is the scenario file they all read.
std::vector<Command> child_commands(const RunSpec& spec, const std::string& scenario_path);

// With DDS-Security on: ok iff the security folder holds the files of every
// participant of the run (world, every ego_K and agent_K, and `watcher`, the
// launcher or conductor); else the error names the first file missing.
Status check_identities(const RunSpec& spec, const std::string& watcher);

// <out_dir>/world.progress: where the world keeps its progress, so that a
// restarted world resumes the run (world_progress.h).
std::string world_progress_path(const RunSpec& spec);

// Writes the run's scenario to <out_dir>/scenario.pbtxt, whole (processes
// of one run write it concurrently and read it at once); its path, or why
// it could not be written.
Result<std::string> write_scenario(const RunSpec& spec);

// Claims the lowest free agent id in 1..agents for this process by creating
// <out_dir>/agent_ids/agent_K exclusively, holding "<host> <pid>". Lets
// replicas of one container service become agent_1..N. A claim of the same
// host whose process is gone (a restarted container) is taken back.
Result<int> claim_agent_id(const std::string& out_dir, int agents, const std::string& host);

}  // namespace actformer::launcher
