#pragma once
// A child process started with posix_spawn: argv[0] is the executable path;
// stdout and stderr optionally go to a file (truncated, or appended to). The destructor kills (SIGKILL)
// and reaps a child that is still running, so no test leaves orphans.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "common/core/status.h"

namespace actformer::process {

class ChildProcess {
 public:
  static Result<ChildProcess> spawn(const std::vector<std::string>& argv, const std::string& log_path = "",
                                    bool append_log = false);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  // Exit code once the child ended (128 + signal if it was killed);
  // nullopt if it is still running after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  // CPU seconds (user + system) the child used, once it was reaped; 0 before.
  double cpu_seconds() const { return cpu_s_; }
  // Sends `signal` (e.g. SIGTERM); no-op if already reaped.
  void signal(int signal);

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  std::optional<int> poll();
  void kill_and_reap();

  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  double cpu_s_ = 0;
};

}  // namespace actformer::process
