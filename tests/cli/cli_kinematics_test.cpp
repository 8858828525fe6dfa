// sabci-cli ik / fk / --help / --version against CLI.md.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

TEST(Cli, VersionAndHelpAtEveryLevel) {
  const CliRun v = runCli("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out.rfind("sabci-cli ", 0), 0u);
  const CliRun h = runCli("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("ik"), std::string::npos);
  for (const char* c : {"ik --help", "fk --help"}) {
    const CliRun r = runCli(c);
    EXPECT_EQ(r.status, 0) << c;
    EXPECT_NE(r.out.find("usage:"), std::string::npos) << c;
  }
  EXPECT_EQ(runCli("").status, 2);
  EXPECT_EQ(runCli("frobnicate").status, 2);
  EXPECT_EQ(runCli("ik 1 2").status, 2);
  EXPECT_EQ(runCli("ik 1 2 3 --bogus").status, 2);
  EXPECT_EQ(runCli("ik a 2 3").status, 2);
}

TEST(Cli, IkJsonHasTheContractKeys) {
  const CliRun r = runCli("ik 0 300 -49 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["reachable"].get<bool>());
  EXPECT_EQ(j["target_mm"], json::array({0.0, 300.0, -49.0}));
  for (const char* k : {"J0", "J2", "J3"}) EXPECT_TRUE(j["joints_deg"].contains(k));
  for (const char* k : {"J1", "J2", "J3", "E"}) EXPECT_EQ(j["points_mm"][k].size(), 3u);
  EXPECT_EQ(j["effector_link"], "tool_point");
  EXPECT_TRUE(j["urdf_joints_rad"].contains("J0"));
  EXPECT_TRUE(j["urdf_joints_rad"].contains("J3"));
  for (const char* id : {"1", "2", "3", "4"}) {
    ASSERT_TRUE(j["ticks"].contains(id)) << id;
    EXPECT_GE(j["ticks"][id].get<int>(), 0);
    EXPECT_LE(j["ticks"][id].get<int>(), 1023);
  }
  EXPECT_NEAR(j["points_mm"]["E"][1].get<double>(), 300.0, 1e-6);
}

TEST(Cli, FkOfIkAnglesGivesTheTarget) {
  const json ik = json::parse(runCli("ik 50 250 -20 --json").out);
  std::ostringstream args;
  args.precision(17);
  args << "fk " << ik["joints_deg"]["J0"].get<double>() << " " << ik["joints_deg"]["J2"].get<double>() << " "
       << ik["joints_deg"]["J3"].get<double>() << " --json";
  const CliRun r = runCli(args.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const json fk = json::parse(r.out);
  EXPECT_NEAR(fk["effector_mm"][0].get<double>(), 50.0, 1e-6);
  EXPECT_NEAR(fk["effector_mm"][1].get<double>(), 250.0, 1e-6);
  EXPECT_NEAR(fk["effector_mm"][2].get<double>(), -20.0, 1e-6);
  EXPECT_TRUE(fk["within_limits"].get<bool>());
}

TEST(Cli, RefusedTargetsExit3WithAReason) {
  const CliRun r = runCli("ik 0 0 200 --json");
  EXPECT_EQ(r.status, 3);
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["reachable"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("z axis"), std::string::npos);
  const CliRun far = runCli("ik 0 900 0");
  EXPECT_EQ(far.status, 3);
  EXPECT_NE(far.err.find("out of reach"), std::string::npos);
}

TEST(Cli, IkBatchGivesOneJsonObjectPerLine) {
  const CliRun r = runCli("ik --batch --json", "0 155.5 284.3\n0 300 -49\n# comment\n0 900 0\n");
  EXPECT_EQ(r.status, 3);  // one target refused
  std::istringstream lines(r.out);
  std::string line;
  std::vector<json> objs;
  while (std::getline(lines, line)) objs.push_back(json::parse(line));
  ASSERT_EQ(objs.size(), 3u);
  EXPECT_TRUE(objs[0]["reachable"].get<bool>());
  EXPECT_TRUE(objs[1]["reachable"].get<bool>());
  EXPECT_FALSE(objs[2]["reachable"].get<bool>());
  const CliRun bad = runCli("ik --batch --json", "1 2\n");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("stdin:1: target"), std::string::npos);
}
