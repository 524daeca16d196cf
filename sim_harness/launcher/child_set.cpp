#include "sim_harness/launcher/child_set.h"

#include <csignal>

#include <spdlog/spdlog.h>

namespace actformer::launcher {
namespace {
using Clock = std::chrono::steady_clock;
}

ChildSet::Child* ChildSet::find(const std::string& name) {
  for (Child& child : children_) {
    if (child.name == name) return &child;
  }
  return nullptr;
}

Status ChildSet::start(const std::string& name, std::vector<std::string> args) {
  auto process = process::ChildProcess::spawn(args, out_dir_ + "/" + name + ".log");
  if (!process.is_ok()) return process.status();
  children_.push_back({name, std::move(args), std::move(process).value()});
  return Status::ok();
}

Status ChildSet::apply(const ProcessFault& fault, int* pid) {
  Child* child = find(fault.target);
  if (child == nullptr) return Status::invalid_argument("fault target '" + fault.target + "' is not a process of this run");
  using Action = ProcessFault::Action;
  switch (fault.action) {
    case Action::kKill: child->process.signal(SIGKILL); child->faulted = true; break;
    case Action::kTerm: child->process.signal(SIGTERM); child->faulted = true; break;
    case Action::kStop: child->process.signal(SIGSTOP); break;
    case Action::kCont: child->process.signal(SIGCONT); break;
    case Action::kPartition: child->process.signal(SIGUSR1); break;
    case Action::kHeal: child->process.signal(SIGUSR2); break;
    case Action::kRestart: {
      child->process.signal(SIGKILL);
      child->process.wait_for(std::chrono::seconds(5));
      retired_cpu_s_[child->name] += child->process.cpu_seconds();
      auto process = process::ChildProcess::spawn(child->args, out_dir_ + "/" + child->name + ".log", /*append_log=*/true);
      if (!process.is_ok()) return process.status();
      child->process = std::move(process).value();
      child->faulted = false;
      break;
    }
  }
  if (pid != nullptr) *pid = child->process.pid();
  return Status::ok();
}

std::optional<int> ChildSet::exit_code(const std::string& name) {
  Child* child = find(name);
  return child == nullptr ? std::nullopt : child->process.wait_for(std::chrono::milliseconds(0));
}

std::string ChildSet::check(bool world_done, bool all_frames_done) {
  for (Child& child : children_) {
    const auto code = child.process.wait_for(std::chrono::milliseconds(0));
    if (code && *code != 0 && !child.faulted) {
      return child.name + " exited with " + std::to_string(*code) + " (see " + out_dir_ + "/" + child.name + ".log)";
    }
  }
  for (Child& child : children_) {
    if (world_done || all_frames_done || child.faulted || !child.process.wait_for(std::chrono::milliseconds(0))) continue;
    if (!early_exit_) {
      early_exit_ = Clock::now();
      spdlog::info("launcher: {} ended before the world; waiting up to {} s for the world", child.name, kWorldGraceS);
    }
    if (Clock::now() - *early_exit_ > std::chrono::seconds(kWorldGraceS)) {
      return "the world did not finish within " + std::to_string(kWorldGraceS) + " s after " + child.name + " ended (see " +
             out_dir_ + "/world.log)";
    }
    break;
  }
  return "";
}

void ChildSet::stop_all() {
  for (Child& child : children_) {
    child.process.signal(SIGCONT);  // a stopped child cannot act on SIGTERM
    child.process.signal(SIGTERM);
  }
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  for (Child& child : children_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (!child.process.wait_for(std::max(left, std::chrono::milliseconds(1)))) child.process.signal(SIGKILL);
  }
}

std::map<std::string, double> ChildSet::cpu_seconds() const {
  std::map<std::string, double> cpu = retired_cpu_s_;
  for (const Child& child : children_) cpu[child.name] += child.process.cpu_seconds();
  return cpu;
}

}  // namespace actformer::launcher
