#include "common/core/idle_thread.h"

#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

namespace actformer {

bool run_this_thread_when_idle() {
  const auto tid = static_cast<pid_t>(::gettid());
  sched_param param{};
  param.sched_priority = 0;
  if (::sched_setscheduler(tid, SCHED_IDLE, &param) == 0) return true;
  return ::setpriority(PRIO_PROCESS, static_cast<id_t>(tid), 19) == 0;
}

bool run_this_thread_normally() {
  const auto tid = static_cast<pid_t>(::gettid());
  sched_param param{};
  param.sched_priority = 0;
  return ::sched_setscheduler(tid, SCHED_OTHER, &param) == 0 && ::setpriority(PRIO_PROCESS, static_cast<id_t>(tid), 0) == 0;
}

}  // namespace actformer
