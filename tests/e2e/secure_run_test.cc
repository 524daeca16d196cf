// The launcher with --security over real Fast DDS: a secure 3-car active
// run (identities, permissions and encryption from scripts/make-certs)
// fuses exactly what the plain run of the same scenario fuses, and a folder
// that lacks a participant's identity is refused before anything starts,
// naming the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/config/record_io.h"
#include "common/process/child_process.h"
#include "sim_harness/launcher/fault_report.h"
#include "tests/support/make_certs.h"
#include "tests/support/slurp.h"

namespace actformer {
namespace {

const std::string kScenario = std::string(ACTFORMER_SOURCE_DIR) + "/tests/e2e/small_intersection.pbtxt";

struct SecureLaunch {
  std::optional<int> code;
  std::string dir;
  nlohmann::json ego_stats;
  std::vector<config::FrameRecord> records;
};

SecureLaunch launch(const std::string& name, const std::string& domain, const std::vector<std::string>& extra) {
  const std::string out = ::testing::TempDir() + "/secure_" + name;
  std::filesystem::remove_all(out);
  std::vector<std::string> args = {ACTFORMER_LAUNCH, "--scenario", kScenario, "--cars", "3", "--frames", "8", "--modes", "active",
                                   "--transport", "udp", "--domain", domain, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  SecureLaunch run;
  auto launcher = process::ChildProcess::spawn(args, out + ".log");
  if (!launcher.is_ok()) return run;
  run.code = launcher->wait_for(std::chrono::seconds(240));
  run.dir = out + "/3cars_active";
  run.ego_stats = nlohmann::json::parse(testing::slurp(run.dir + "/ego_stats.json"), nullptr, false);
  if (auto records = config::read_records(run.dir + "/records.pb"); records.is_ok()) run.records = *records;
  return run;
}

std::string make_certs(const std::string& name, int agents) {
  const std::string dir = ::testing::TempDir() + "/secure_certs_" + name;
  return testing::make_certs(dir, "--agents " + std::to_string(agents)) ? dir : "";
}

TEST(SecureRun, FusesExactlyWhatThePlainRunFuses) {
  const std::string certs = make_certs("two", 2);
  ASSERT_FALSE(certs.empty());
  const SecureLaunch plain = launch("plain", "76", {});
  const SecureLaunch secure = launch("run", "77", {"--security", certs});
  ASSERT_EQ(plain.code, 0) << testing::tail(::testing::TempDir() + "/secure_plain.log", 15);
  ASSERT_EQ(secure.code, 0) << testing::tail(::testing::TempDir() + "/secure_run.log", 15)
                            << testing::tail(secure.dir + "/ego.log", 10);
  ASSERT_EQ(secure.records.size(), 8u);
  const launcher::DetectionAgreement same = launcher::compare_detections(secure.records, plain.records);
  EXPECT_EQ(same.compared, 8);
  EXPECT_EQ(same.identical, same.compared);
  EXPECT_EQ(secure.ego_stats["forged_samples"], 0) << "an authenticated agent was not known by its own name";
  EXPECT_EQ(secure.ego_stats["partner_outcomes"].value("ok", 0), 16) << secure.ego_stats.dump();
  // The processes really ran secure: each was handed the folder.
  for (const char* node : {"world", "ego", "agent_1", "agent_2"}) {
    EXPECT_NE(testing::slurp(secure.dir + "/" + node + ".log").find("DDS-Security on"), std::string::npos) << node;
  }
}

TEST(SecureRun, AFolderWithoutAnAgentsIdentityIsRefusedByName) {
  const std::string certs = make_certs("one", 1);  // a 3-car run needs agent_2 too
  ASSERT_FALSE(certs.empty());
  const SecureLaunch run = launch("missing", "78", {"--security", certs});
  EXPECT_EQ(run.code, 1);
  const std::string log = testing::slurp(::testing::TempDir() + "/secure_missing.log");
  EXPECT_NE(log.find("agent_2.pem"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(run.dir + "/world.log")) << "processes were started anyway";
}

}  // namespace
}  // namespace actformer
