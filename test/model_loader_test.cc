// wbc::Model from URDF: the TowrISIR model's structure, and one clear error per broken file.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <regex>

#include "test/support/bad_corpus.h"
#include "wbc/errors.h"
#include "wbc/model.h"

namespace {

const std::string kUrdf = std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf";
const std::string kBadDir = std::string(WBCD_TEST_DATA_DIR) + "/bad/";

TEST(TowrisirModel, HasTheBodiesAndDegreesOfFreedomOfThePaper) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  EXPECT_EQ(model.num_bodies(), 23);
  EXPECT_EQ(model.nv(), 28);
  EXPECT_EQ(model.nq(), 29);
  EXPECT_EQ(model.num_joints(), 22);
  EXPECT_EQ(model.body(0).name, "base");
  EXPECT_EQ(model.body(0).parent, -1);
}

TEST(TowrisirModel, JointOrderIsLegsThenWheelsThenArm) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  const std::vector<std::string> expected = {
      "lf_haa", "lf_hfe", "lf_kfe", "rf_haa", "rf_hfe",   "rf_kfe",   "lh_haa",   "lh_hfe",
      "lh_kfe", "rh_haa", "rh_hfe", "rh_kfe", "lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel",
      "arm_1",  "arm_2",  "arm_3",  "arm_4",  "arm_5",    "arm_6"};
  EXPECT_EQ(model.JointNames(), expected);
  for (int i = 1; i < model.num_bodies(); ++i) {
    EXPECT_LT(model.body(i).parent, i) << "parent must precede child";
    EXPECT_EQ(model.body(i).v_index, 5 + i);
    EXPECT_EQ(model.body(i).q_index, 6 + i);
  }
}

TEST(TowrisirModel, QuadrupedSetIsBodies1To17AndArmTheRest) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  ASSERT_EQ(model.quadruped_bodies().size(), 17u);
  ASSERT_EQ(model.arm_bodies().size(), 6u);
  for (int i = 0; i < 17; ++i) EXPECT_EQ(model.quadruped_bodies()[static_cast<std::size_t>(i)], i);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(model.arm_bodies()[static_cast<std::size_t>(i)], 17 + i);
  double quadruped = 0.0;
  for (int i : model.quadruped_bodies()) quadruped += model.body(i).inertia.mass();
  EXPECT_DOUBLE_EQ(model.quadruped_mass(), quadruped);
  EXPECT_GT(model.total_mass(), model.quadruped_mass());
}

TEST(TowrisirModel, WheelsAreContinuousAndEveryJointHasLimits) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  for (int i = 1; i < model.num_bodies(); ++i) {
    const wbc::Body& b = model.body(i);
    const bool wheel = b.joint_name.find("wheel") != std::string::npos;
    EXPECT_EQ(b.joint_type, wheel ? wbc::JointType::kContinuous : wbc::JointType::kRevolute)
        << b.joint_name;
    EXPECT_GT(b.limits.effort, 0.0) << b.joint_name;
    EXPECT_GT(b.limits.velocity, 0.0) << b.joint_name;
    if (!wheel) {
      EXPECT_LT(b.limits.lower, b.limits.upper) << b.joint_name;
    } else {
      EXPECT_TRUE(std::isinf(b.limits.lower)) << b.joint_name;
    }
  }
}

TEST(TowrisirModel, InertiasArePhysical) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  for (const wbc::Body& b : model.bodies()) {
    EXPECT_GT(b.inertia.mass(), 0.0) << b.name;
    const Eigen::Vector3d d =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia.inertia_com()).eigenvalues();
    EXPECT_GT(d(0), 0.0) << b.name;
    EXPECT_LE(d(2), d(0) + d(1) + 1e-12) << b.name;
    // The 6x6 spatial inertia about the body origin is symmetric positive definite.
    const Eigen::Matrix<double, 6, 6> I = b.inertia.Matrix();
    EXPECT_LT((I - I.transpose()).norm(), 1e-12) << b.name;
    using Solver6 = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>;
    EXPECT_GT(Solver6(I).eigenvalues()(0), 0.0) << b.name;
  }
}

TEST(TowrisirModel, EndEffectorIsAMergedFrameOfTheLastArmLink) {
  const wbc::Model model = wbc::Model::FromUrdfFile(kUrdf);
  const int ee = model.FindFrame("arm_ee");
  ASSERT_GE(ee, 0);
  const wbc::Frame& frame = model.frames()[static_cast<std::size_t>(ee)];
  EXPECT_EQ(model.body(frame.body).name, "arm_link_6");
  EXPECT_NEAR(frame.X_BF.translation().x(), 0.10, 1e-12);
}

TEST(MiniModel, FixedChildInertiaIsLumpedIntoItsParent) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="lump">
  <link name="a"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="b"><inertial><mass value="3"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/></joint>
</robot>)";
  const wbc::Model model = wbc::Model::FromUrdfString(urdf, "lump.urdf", "");
  ASSERT_EQ(model.num_bodies(), 1);
  EXPECT_DOUBLE_EQ(model.body(0).inertia.mass(), 5.0);
  EXPECT_NEAR(model.body(0).inertia.com().x(), 0.6, 1e-12);
  // Parallel axis: Iyy = 1 + 1 + 2*0.6^2 + 3*0.4^2 = 3.2.
  EXPECT_NEAR(model.body(0).inertia.inertia_com()(1, 1), 3.2, 1e-12);
  EXPECT_NEAR(model.body(0).inertia.inertia_com()(0, 0), 2.0, 1e-12);
}

TEST(ModelErrors, MissingFileIsNamed) {
  try {
    wbc::Model::FromUrdfFile(kBadDir + "does_not_exist.urdf");
    FAIL() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.urdf: cannot open URDF file"),
              std::string::npos)
        << e.what();
  }
}

class BrokenUrdf : public ::testing::TestWithParam<wbcd::test::BadCase> {};

TEST_P(BrokenUrdf, GivesItsOwnErrorWithFileAndLine) {
  const wbcd::test::BadCase& c = GetParam();
  try {
    wbc::Model::FromUrdfFile(kBadDir + c.file, "");
    FAIL() << c.file << " loaded without error";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.expected), std::string::npos) << "got: " << what;
    EXPECT_NE(what.find(c.file), std::string::npos) << "file not named: " << what;
    // urdfdom-level errors carry no line; every fault of the corpus is caught before that.
    EXPECT_TRUE(std::regex_search(what, std::regex(c.file + ":[0-9]+: ")))
        << "no line number: " << what;
  }
}

std::vector<wbcd::test::BadCase> UrdfCases() {
  return wbcd::test::BadCasesWithExtension(kBadDir + "manifest.txt", ".urdf");
}

std::string CaseName(const ::testing::TestParamInfo<wbcd::test::BadCase>& info) {
  return wbcd::test::BadCaseName(info.param);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BrokenUrdf, ::testing::ValuesIn(UrdfCases()), CaseName);

TEST(BrokenUrdfCorpus, HasAtLeastFifteenDistinctFaults) { EXPECT_GE(UrdfCases().size(), 15u); }

}  // namespace
