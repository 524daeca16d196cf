#pragma once
// Background work that must not compete with a node's hot threads.
//
// run_this_thread_when_idle() moves the calling thread to Linux's
// SCHED_IDLE policy: the scheduler runs it only on CPU time that no
// normal-priority thread wants, so encoding or sending a recording takes
// the gaps the frame leaves instead of a share of the frame. Where the
// policy is refused, the thread falls back to the lowest nice value (19).
// Returns false if neither could be set (the thread keeps its priority);
// work on the thread is unaffected either way.
//
// run_this_thread_normally() moves it back to SCHED_OTHER at nice 0, for
// work that has fallen behind; false where that is refused (an
// unprivileged thread whose RLIMIT_NICE does not allow nice 0).

namespace actformer {

bool run_this_thread_when_idle();
bool run_this_thread_normally();

}  // namespace actformer
