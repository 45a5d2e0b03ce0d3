// wbcd-model dynamics, run as a user would: its JSON numbers are the library's (the numbers the
// other dynamics tests check) for the sample state in test/data/dynamics.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "test/support/run_tool.h"
#include "tools/model/dynamics_command.h"
#include "wbc/dynamics/tick_dynamics.h"
#include "wbc/model.h"

namespace {

const std::string kUrdf = std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf";
const std::string kState = std::string(WBCD_TEST_DATA_DIR) + "/dynamics/state_nominal_rolling.json";

struct ToolRun {
  int exit_code;
  std::string out;
};

ToolRun RunTool(const std::string& args) {
  const wbcd::test::ToolRun run = wbcd::test::RunCommand(std::string(WBCD_MODEL_TOOL) + " " + args);
  return {run.exit_code, run.output};
}

// JSON doubles round-trip exactly (17 significant digits): the tool must print the library's
// numbers bit for bit.
void ExpectMatrixEq(const nlohmann::json& rows, const Eigen::MatrixXd& m, const std::string& what) {
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(m.rows())) << what;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    ASSERT_EQ(rows[static_cast<std::size_t>(r)].size(), static_cast<std::size_t>(m.cols())) << what;
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      EXPECT_EQ(rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(),
                m(r, c))
          << what << " (" << r << ", " << c << ")";
    }
  }
}

void ExpectVectorEq(const nlohmann::json& a, const Eigen::VectorXd& v, const std::string& what) {
  ASSERT_EQ(a.size(), static_cast<std::size_t>(v.size())) << what;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    EXPECT_EQ(a[static_cast<std::size_t>(i)].get<double>(), v(i)) << what << " " << i;
  }
}

TEST(WbcdModelDynamics, JsonReproducesTheLibraryNumbers) {
  const ToolRun run = RunTool("dynamics " + kUrdf + " --state " + kState + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json doc = nlohmann::json::parse(run.out);

  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  Eigen::VectorXd q;
  Eigen::VectorXd v;
  wbcd::tools::LoadDynamicsState(kState, model, &q, &v);
  EXPECT_EQ(q.size(), 29);
  EXPECT_DOUBLE_EQ(q(2), 0.4735);
  EXPECT_DOUBLE_EQ(v(3), 1.0);
  wbc::TickDynamics dyn(model, wbc::TickDynamicsConfig{});
  ASSERT_TRUE(dyn.Update(q, v));
  ExpectMatrixEq(doc["M"], dyn.M(), "M");
  ExpectVectorEq(doc["C_plus_G"], dyn.nle(), "C+G");
  ExpectVectorEq(doc["G"], dyn.gravity(), "G");
  for (std::size_t c = 0; c < 4; ++c) {
    ExpectMatrixEq(doc["contacts"][c]["Jc"],
                   Eigen::MatrixXd(dyn.Jc().middleRows<3>(3 * static_cast<Eigen::Index>(c))), "Jc");
  }
  ExpectMatrixEq(doc["end_effector"]["J_mixed"], Eigen::MatrixXd(dyn.J_ee()), "J_ee");
  ExpectVectorEq(doc["quadruped_com_W"], Eigen::VectorXd(dyn.quadruped().p_WG), "com");
  ExpectMatrixEq(doc["JG"], Eigen::MatrixXd(dyn.quadruped().J_G), "JG");
}

TEST(WbcdModelDynamics, TextFormAndErrors) {
  const ToolRun text = RunTool("dynamics " + kUrdf + " --state " + kState);
  ASSERT_EQ(text.exit_code, 0) << text.out;
  EXPECT_NE(text.out.find("quadruped_com_W"), std::string::npos);
  EXPECT_NE(text.out.find("Jc rh_wheel"), std::string::npos);
  const ToolRun missing = RunTool("dynamics " + kUrdf + " --state /nonexistent.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("/nonexistent.json"), std::string::npos) << missing.out;
  const ToolRun usage = RunTool("dynamics " + kUrdf);
  EXPECT_EQ(usage.exit_code, 2);
}

}  // namespace
