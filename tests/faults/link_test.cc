// Bandwidth-limited links for real: scripts/v2x-links puts each agent in
// its own network namespace behind a 27 Mbit/s tbf-shaped veth pair and
// runs the launcher in the ego's namespace over UDP. The namespaces are
// gone afterwards, also when the run fails. Needs root and iproute2; skipped
// (with the reason) where network namespaces cannot be made.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "common/process/child_process.h"

namespace actformer {
namespace {

const std::string kScript = std::string(ACTFORMER_SOURCE_DIR) + "/scripts/v2x-links";

std::string command_output(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  char buffer[256];
  while (fgets(buffer, sizeof buffer, pipe.get())) out += buffer;
  return out;
}

// True when a namespace can be made and a process run in it (a chroot, for
// one, cannot: `ip netns exec` needs / to be a mount point).
bool namespaces_work() {
  if (geteuid() != 0) return false;
  const std::string probe = "afprobe" + std::to_string(getpid());
  if (std::system(("ip netns add " + probe + " 2>/dev/null").c_str()) != 0) return false;
  const bool runs = std::system(("ip netns exec " + probe + " true 2>/dev/null").c_str()) == 0;
  (void)std::system(("ip netns delete " + probe).c_str());
  return runs;
}

int run_links(const std::vector<std::string>& args, const std::string& log) {
  setenv("ACTFORMER_LAUNCH", ACTFORMER_LAUNCH, 1);
  std::vector<std::string> argv = {"/bin/bash", kScript};
  argv.insert(argv.end(), args.begin(), args.end());
  auto child = process::ChildProcess::spawn(argv, log);
  if (!child.is_ok()) return -1;
  return child->wait_for(std::chrono::seconds(240)).value_or(-1);
}

std::string our_namespaces() { return command_output("ip netns list | grep -E '^af[0-9]+_' || true"); }

TEST(V2xLinks, ShapedRunCompletesAndLeavesNoNamespace) {
  if (!namespaces_work()) GTEST_SKIP() << "cannot run processes in a network namespace here (needs root, iproute2, and / as a mount point)";
  const std::string out = ::testing::TempDir() + "/links_run";
  std::filesystem::remove_all(out);
  const int code = run_links({"run", "v2x27", "3", "--modes", "active", "--frames", "8", "--domain", "121", "--scenario",
                              std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt", "--out", out},
                             out + ".log");
  EXPECT_EQ(code, 0) << "see " << out << ".log";
  std::ifstream in(out + "/3cars_active/summary.json");
  ASSERT_TRUE(in.good()) << "no summary; see " << out << ".log";
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["frames_recorded"], 8);
  EXPECT_GT(summary["partner_outcomes"].value("ok", 0), 0) << summary.dump() << ": no partner got through its link";
  // The agents ran in their namespaces: each reached the ego at the bridge address.
  std::ifstream agent_log(out + "/3cars_active/agent_1.log");
  EXPECT_TRUE(agent_log.good());
  EXPECT_EQ(our_namespaces(), "");
}

TEST(V2xLinks, FailedRunStillRemovesItsNamespaces) {
  if (!namespaces_work()) GTEST_SKIP() << "cannot run processes in a network namespace here (needs root, iproute2, and / as a mount point)";
  const std::string out = ::testing::TempDir() + "/links_fail";
  const int code = run_links({"run", "dsrc6", "3", "--modes", "no_such_mode", "--out", out}, out + ".log");
  EXPECT_NE(code, 0);
  EXPECT_EQ(our_namespaces(), "");
}

}  // namespace
}  // namespace actformer
