// wbc::Model from URDF: the TowrISIR model's structure, one clear error per broken file, and the
// limits of size, depth and numbers that the loader checks before and beside urdfdom.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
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

// --- What the loader refuses before and beside urdfdom (docs/robot-model.md) -----------------

// A valid one-body robot whose <link> holds `inside` (extension elements, comments).
std::string RobotWith(const std::string& inside) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\">\n    <inertial>"
         "<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
         "</inertial>\n" +
         inside + "  </link>\n</robot>\n";
}

// `levels` nested elements, one per line.
std::string Nested(int levels) {
  std::string open, close;
  for (int i = 0; i < levels; ++i) {
    open += "<n>\n";
    close += "</n>\n";
  }
  return open + close;
}

std::string LoadError(const std::string& xml, const std::string& name) {
  try {
    wbc::Model::FromUrdfString(xml, name, "");
  } catch (const wbc::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelLimits, DeepNestingIsRefusedBeforeTheXmlParserAndFast) {
  // 50 000 levels overflowed the stack in TinyXML's recursion; 20 000 took seconds.
  const std::string xml = RobotWith(Nested(50000));
  const auto start = std::chrono::steady_clock::now();
  const std::string what = LoadError(xml, "deep.urdf");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // <robot> (line 2) is level 1, <link> (line 3) level 2, the <n> on line 5 + k level 3 + k:
  // level 65 is on line 67.
  EXPECT_EQ(what.rfind("deep.urdf:67: elements nested deeper than 64 levels", 0), 0u) << what;
  // The depth check reads the text once and stops at the limit: milliseconds, also under
  // the sanitizers.
  EXPECT_LT(seconds, 0.5);
}

TEST(ModelLimits, DepthLimitIsSixtyFourLevels) {
  // robot (1) > link (2) > 62 levels = 64: loads (urdfdom ignores unknown elements).
  EXPECT_NO_THROW(wbc::Model::FromUrdfString(RobotWith(Nested(62)), "d64.urdf", ""));
  EXPECT_NE(LoadError(RobotWith(Nested(63)), "d65.urdf").find("nested deeper than 64 levels"),
            std::string::npos);
  // Self-closing elements do not stay open; comments, CDATA and quoted values are not elements.
  std::string flat;
  for (int i = 0; i < 200; ++i) flat += "<e a=\"x > y\"/><!-- <c><c><c> --><e b='<q>'></e>\n";
  flat += "<x><![CDATA[<a><a><a>]]></x>\n";
  EXPECT_NO_THROW(wbc::Model::FromUrdfString(RobotWith(flat + Nested(62)), "flat.urdf", ""));
}

TEST(ModelLimits, TextLargerThanSixteenMebibytesIsRefused) {
  const std::size_t limit = std::size_t{16} << 20;
  std::string xml = RobotWith("");
  const std::string padding = "<!-- " + std::string(limit - xml.size() - 10, ' ') + " -->\n";
  xml += padding;  // exactly the limit: accepted
  ASSERT_EQ(xml.size(), limit);
  EXPECT_NO_THROW(wbc::Model::FromUrdfString(xml, "big.urdf", ""));
  xml += " ";
  EXPECT_EQ(LoadError(xml, "big.urdf").rfind("big.urdf: the URDF is larger than the limit of ", 0),
            0u);

  // From a file: refused after reading at most the limit and one buffer, naming the file.
  const std::string path = ::testing::TempDir() + "/too_big.urdf";
  std::ofstream(path) << xml;
  try {
    wbc::Model::FromUrdfFile(path, "");
    FAIL() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": the URDF is larger than the limit", 0), 0u)
        << e.what();
  }
  std::remove(path.c_str());
}

const char* const kTwoLinks = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="a"><inertial><mass value="MASS"/><inertia ixx="DIAG" ixy="0" ixz="0" iyy="DIAG" iyz="0" izz="DIAG"/></inertial></link>
  <link name="b"><inertial><origin xyz="INERTIAL_XYZ"/><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="XYZ" rpy="RPY"/><axis xyz="AXIS"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>)";

// kTwoLinks with its placeholders replaced: `values`, the others at ordinary values.
std::string TwoLinks(std::map<std::string, std::string> values) {
  const std::map<std::string, std::string> defaults = {
      {"MASS", "2"},      {"DIAG", "1"},    {"INERTIAL_XYZ", "0 0 0"},
      {"XYZ", "0 0 0.1"}, {"RPY", "0 0 0"}, {"AXIS", "0 0 1"}};
  std::string xml = kTwoLinks;
  for (const auto& [key, fallback] : defaults) {
    const std::string value = values.count(key) != 0 ? values[key] : fallback;
    for (std::size_t at = xml.find(key); at != std::string::npos; at = xml.find(key, at)) {
      xml.replace(at, key.size(), value);
      at += value.size();
    }
  }
  return xml;
}

TEST(ModelLimits, NumbersAtTheLimitsLoad) {
  const wbc::Model model = wbc::Model::FromUrdfString(TwoLinks({{"MASS", "1e4"},
                                                                {"DIAG", "1e4"},
                                                                {"INERTIAL_XYZ", "1e3 0 0"},
                                                                {"XYZ", "0 -1e3 0"},
                                                                {"RPY", "6.3 -6.3 +3.14"},
                                                                {"AXIS", "1e6 0 0"}}),
                                                      "limits.urdf", "");
  EXPECT_DOUBLE_EQ(model.body(0).inertia.mass(), 1e4);
  EXPECT_NEAR(model.body(1).inertia.com().x(), 1e3, 1e-9);
  EXPECT_EQ(model.body(1).axis_B, Eigen::Vector3d(1, 0, 0));
}

TEST(ModelLimits, AxisIsNormalized) {
  const wbc::Model model =
      wbc::Model::FromUrdfString(TwoLinks({{"AXIS", "0 3 4"}}), "axis.urdf", "");
  EXPECT_TRUE(model.body(1).axis_B.isApprox(Eigen::Vector3d(0, 0.6, 0.8), 1e-15))
      << model.body(1).axis_B.transpose();
}

TEST(ModelLimits, EachRefusalNamesTheFileTheLineAndTheNumber) {
  struct Case {
    std::string key, value, expected;
  };
  const Case cases[] = {
      {"AXIS", "1e308 1 0",
       "two.urdf:6: joint 'j': <axis xyz> '1e308 1 0' has a component of "
       "1e+308, above the limit of 1e+06"},
      {"AXIS", "1e-10 0 0", "two.urdf:6: joint 'j' has a zero or invalid <axis> '1e-10 0 0'"},
      {"AXIS", "0 1", "two.urdf:6: joint 'j': <axis xyz> '0 1' is not three numbers"},
      {"AXIS", "0 1 0 0", "two.urdf:6: joint 'j': <axis xyz> '0 1 0 0' is not three numbers"},
      {"AXIS", "0 0x1 0", "two.urdf:6: joint 'j': <axis xyz> '0 0x1 0' is not three numbers"},
      {"XYZ", "0 0 -inf",
       "two.urdf:6: joint 'j': <origin xyz> '0 0 -inf' has a component '-inf' "
       "that is not a finite number"},
      {"XYZ", "800 800 0", "two.urdf:6: joint 'j': <origin xyz> '800 800 0' is 1131.37 m away"},
      {"RPY", "0 NaN 0", "two.urdf:6: joint 'j': <origin rpy> '0 NaN 0' has a component 'NaN'"},
      {"RPY", "0 0 -180", "two.urdf:6: joint 'j': <origin rpy> '0 0 -180' has an angle of 180 rad"},
      {"INERTIAL_XYZ", "1e30 0 0",
       "two.urdf:4: link 'b': <inertial> <origin xyz> '1e30 0 0' is 1e+30 m away, above the limit "
       "of 1000 m"},
      {"MASS", "inf", "two.urdf:3: link 'a': <mass value> 'inf' is not a finite number"},
      {"MASS", "1e400", "two.urdf:3: link 'a': <mass value> '1e400' is not a finite number"},
      {"MASS", "20000",
       "two.urdf:3: link 'a': <mass value> 20000 kg is above the limit of 10000 kg"},
      {"DIAG", "nan", "two.urdf:3: link 'a': <inertia ixx> 'nan' is not a finite number"},
      {"DIAG", "-2e4", "two.urdf:3: link 'a': <inertia ixx> -20000 kg m^2 is above the limit"},
  };
  for (const Case& c : cases) {
    const std::string what = LoadError(TwoLinks({{c.key, c.value}}), "two.urdf");
    EXPECT_EQ(what.rfind(c.expected, 0), 0u) << c.key << "=" << c.value << ": " << what;
  }
}

}  // namespace
