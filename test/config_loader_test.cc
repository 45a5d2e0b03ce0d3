// wbcd::LoadConfig: the shipped configuration loads, every broken file gives its own error
// naming file, line and key, and defaults are reported.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <tuple>
#include <vector>

#include "daemon/config/config.h"
#include "test/support/bad_corpus.h"
#include "wbc/errors.h"

namespace {

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";
const std::string kBadDir = std::string(WBCD_TEST_DATA_DIR) + "/bad/";

// Loading the shipped file with one --set assignment must be refused, the message naming each
// of `parts` (the key, the file's line, the assignment).
void ExpectOverrideRefused(const std::string& assignment, const std::vector<std::string>& parts) {
  try {
    wbcd::LoadConfig(kConfig, nullptr, {assignment});
    ADD_FAILURE() << assignment << " was accepted";
  } catch (const wbc::ConfigError& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

TEST(ShippedConfig, LoadsAndMatchesTheModel) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(kConfig);
  const wbcd::Config& c = robot.config;
  EXPECT_DOUBLE_EQ(c.control_period_s, 0.001);
  EXPECT_EQ(c.backend, wbcd::BackendType::kSim);
  EXPECT_EQ(c.robot.joints.size(), 22u);
  EXPECT_EQ(c.robot.joints, robot.model.JointNames());
  EXPECT_EQ(c.controller.formulation, wbcd::Formulation::kNullspaceOpspace);
  ASSERT_FALSE(c.controller.tasks.empty());
  for (std::size_t i = 1; i < c.controller.tasks.size(); ++i) {
    EXPECT_LT(c.controller.tasks[i - 1].priority, c.controller.tasks[i].priority);
  }
  EXPECT_EQ(c.controller.tasks.front().type, "com");
  EXPECT_EQ(c.controller.tasks.front().kp.size(), 6);
  EXPECT_EQ(c.robot.nominal_posture.size(), 22);
  EXPECT_EQ(c.lcm.state_channel, "WBCD_STATE");
  EXPECT_TRUE(c.realtime.enabled);
}

TEST(ShippedConfig, ReportsNoDefaultsBecauseEveryKeyIsWritten) {
  std::vector<std::string> defaults;
  wbcd::LoadConfig(kConfig, &defaults);
  EXPECT_TRUE(defaults.empty()) << defaults.front();
}

TEST(Defaults, AreAppliedAndReported) {
  const std::string path = ::testing::TempDir() + "/minimal_defaults.yaml";
  std::ifstream in(kConfig);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  // Drop one optional key of each kind; the loader must fill and report them.
  yaml = std::regex_replace(yaml, std::regex("  eigen_threshold: [^\n]*\n"), "");
  yaml = std::regex_replace(yaml, std::regex("  priority: 80\n"), "");
  yaml = std::regex_replace(yaml, std::regex("urdf: towrisir.urdf"),
                            "urdf: " + std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf");
  std::ofstream(path) << yaml;
  std::vector<std::string> defaults;
  const wbcd::Config c = wbcd::LoadConfig(path, &defaults);
  EXPECT_DOUBLE_EQ(c.controller.eigen_threshold, 1e-6);
  EXPECT_EQ(c.realtime.priority, 80);
  ASSERT_EQ(defaults.size(), 2u);
  EXPECT_EQ(defaults[0], "controller.eigen_threshold = 1e-06 (default)");
  EXPECT_EQ(defaults[1], "realtime.priority = 80 (default)");
}

// One set of defaults: config/wbcd.yaml writes every governor limit with the value of
// GovernorLimits{} (docs/configuration.md's table shows them once).
TEST(SafetyKeys, TheShippedGovernorLimitsAreTheStructsDefaults) {
  const wbcd::Config c = wbcd::LoadConfig(kConfig);
  const wbcd::GovernorLimits defaults;
  static_assert(sizeof(wbcd::GovernorLimits) % sizeof(double) == 0, "doubles only");
  const auto* a = reinterpret_cast<const double*>(&c.safety.governor);
  const auto* b = reinterpret_cast<const double*>(&defaults);
  for (std::size_t i = 0; i < sizeof(wbcd::GovernorLimits) / sizeof(double); ++i) {
    EXPECT_EQ(a[i], b[i]) << "field " << i << " of GovernorLimits";
  }
  EXPECT_DOUBLE_EQ(c.safety.command_dwell_s, wbcd::SafetyConfig{}.command_dwell_s);
  EXPECT_DOUBLE_EQ(c.safety.command_max_age_s, wbcd::SafetyConfig{}.command_max_age_s);
  EXPECT_DOUBLE_EQ(c.safety.reference_limits.resume_tolerance_m,
                   wbcd::ReferenceLimits{}.resume_tolerance_m);
  const wbcd::EstimatorLimits estimator;
  EXPECT_EQ(c.safety.estimator.max_speed, estimator.max_speed);
  EXPECT_EQ(c.safety.estimator.joint_limit_margin, estimator.joint_limit_margin);
  EXPECT_EQ(c.safety.estimator.velocity_limit_factor, estimator.velocity_limit_factor);
}

TEST(SafetyKeys, EstimatorLimitsAreRead) {
  const wbcd::Config c =
      wbcd::LoadConfig(kConfig, nullptr, {"safety.estimator.joint_limit_margin=0.05"});
  EXPECT_DOUBLE_EQ(c.safety.estimator.joint_limit_margin, 0.05);
  EXPECT_DOUBLE_EQ(c.safety.estimator.max_speed, wbcd::EstimatorLimits{}.max_speed);
}

// The hand's force row (docs/daemon.md, "Reference validation" and "Reference governor"): the
// governor's two rates are read, and the validator's force bound is the controller's.
TEST(SafetyKeys, TheHandForceRowsLimitsAreRead) {
  const wbcd::Config c = wbcd::LoadConfig(kConfig, nullptr,
                                          {"safety.governor.hand_force_max_rate_n_s=20",
                                           "safety.governor.hand_force_axis_max_rate_rad_s=1.5",
                                           "controller.hand_force.max_force_n=30"});
  EXPECT_DOUBLE_EQ(c.safety.governor.hand_force_max_rate_n_s, 20.0);
  EXPECT_DOUBLE_EQ(c.safety.governor.hand_force_axis_max_rate_rad_s, 1.5);
  EXPECT_DOUBLE_EQ(c.controller.hand_force.max_force_n, 30.0);
  EXPECT_DOUBLE_EQ(c.safety.reference_limits.max_hand_force_n, 30.0);
  const wbcd::Config shipped = wbcd::LoadConfig(kConfig);
  EXPECT_DOUBLE_EQ(shipped.safety.reference_limits.max_hand_force_n,
                   shipped.controller.hand_force.max_force_n);
}

TEST(SafetyKeys, BadValuesNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"safety.governor.com_height_min_m=0.6", "com_height_min_m"},  // above the maximum
      {"safety.governor.max_tilt_rad=2", "safety.governor.max_tilt_rad"},
      {"safety.governor.ee_max_demand_m_s2=-1", "safety.governor.ee_max_demand_m_s2"},
      {"safety.command_dwell_s=-1", "safety.command_dwell_s"},
      {"safety.command_max_age_s=0", "safety.command_max_age_s"},
      {"safety.damping_duration_s=6", "safety.damping_duration_s"},
      {"safety.reference_limits.resume_tolerance_m=-0.1", "resume_tolerance_m"},
      {"safety.estimator.max_speed=0", "safety.estimator.max_speed"},
      {"safety.estimator.joint_limit_margin=-0.1", "safety.estimator.joint_limit_margin"},
      {"safety.estimator.velocity_limit_factor=0.5", "safety.estimator.velocity_limit_factor"},
      {"safety.governor.hand_force_max_rate_n_s=-1", "safety.governor.hand_force_max_rate_n_s"},
      {"safety.governor.hand_force_max_rate_n_s=.nan", "safety.governor.hand_force_max_rate_n_s"},
      {"safety.governor.hand_force_axis_max_rate_rad_s=1000",
       "safety.governor.hand_force_axis_max_rate_rad_s"},
      {"safety.governor.hand_force_axis_max_rate_rad_s=fast",
       "safety.governor.hand_force_axis_max_rate_rad_s"},
  };
  for (const auto& [override_kv, key] : cases)
    ExpectOverrideRefused(override_kv, {key, "wbcd.yaml:"});
}

// The margins of docs/controller.md, "Margins": the friction margin, the slip detection and its
// reaction, the known measurement latency. Read, defaulted, and bad values named.
TEST(ControllerKeys, MarginsAreReadAndBadValuesNameTheKey) {
  const wbcd::Config shipped = wbcd::LoadConfig(kConfig);
  EXPECT_DOUBLE_EQ(shipped.controller.friction_margin, 0.1);
  EXPECT_DOUBLE_EQ(shipped.controller.measurement_latency_s, 0.0);
  const wbc::SlipDetectionParams slip_defaults;
  EXPECT_EQ(shipped.controller.slip.on_speed_m_s, slip_defaults.on_speed_m_s);
  EXPECT_EQ(shipped.controller.slip.off_speed_m_s, slip_defaults.off_speed_m_s);
  EXPECT_EQ(shipped.controller.slip.confirm_ticks, slip_defaults.confirm_ticks);
  EXPECT_EQ(shipped.controller.slip.release_ticks, slip_defaults.release_ticks);
  EXPECT_EQ(shipped.controller.slip.friction_scale, slip_defaults.friction_scale);
  const wbcd::Config set =
      wbcd::LoadConfig(kConfig, nullptr,
                       {"controller.friction_margin=0.2", "controller.measurement_latency_s=0.003",
                        "controller.slip.on_speed_m_s=0.1", "controller.slip.confirm_ticks=3",
                        "controller.slip.friction_scale=1"});
  EXPECT_DOUBLE_EQ(set.controller.friction_margin, 0.2);
  EXPECT_DOUBLE_EQ(set.controller.measurement_latency_s, 0.003);
  EXPECT_DOUBLE_EQ(set.controller.slip.on_speed_m_s, 0.1);
  EXPECT_EQ(set.controller.slip.confirm_ticks, 3);
  EXPECT_DOUBLE_EQ(set.controller.slip.friction_scale, 1.0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"controller.friction_margin=0.95", "controller.friction_margin"},
      {"controller.friction_margin=-0.1", "controller.friction_margin"},
      {"controller.measurement_latency_s=-0.001", "controller.measurement_latency_s"},
      {"controller.measurement_latency_s=0.5", "controller.measurement_latency_s"},
      {"controller.slip.off_speed_m_s=0.1", "off_speed_m_s"},  // above on_speed_m_s
      {"controller.slip.confirm_ticks=0", "controller.slip.confirm_ticks"},
      {"controller.slip.friction_scale=0", "controller.slip.friction_scale"},
      {"controller.slip.nosuch=1", "nosuch"},
  };
  for (const auto& [override_kv, key] : cases) ExpectOverrideRefused(override_kv, {key});
}

// The com task's `angular` key (docs/configuration.md): read for the com task only, and the
// paper's momentum rows refuse a stiffness they have no orientation for.
TEST(ControllerKeys, ComAngularAndTheRemovedWheelImpedanceNameTheKey) {
  std::ifstream in(kConfig);
  std::stringstream text;
  text << in.rdbuf();
  const std::string shipped =
      std::regex_replace(text.str(), std::regex("urdf: towrisir.urdf"),
                         "urdf: " + std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf");
  ASSERT_NE(shipped.find("angular: base_orientation,"), std::string::npos);
  const auto load = [&](const std::string& from, const std::string& to) {
    const std::string path = ::testing::TempDir() + "/com_angular.yaml";
    std::ofstream(path) << (from.empty() ? shipped
                                         : std::regex_replace(shipped, std::regex(from), to));
    return wbcd::LoadConfig(path);
  };
  EXPECT_EQ(load("", "").controller.tasks.front().com_angular, wbc::ComAngular::kBaseOrientation);
  const wbcd::Config momentum = load("angular: base_orientation,\n       kp: \\[100, 100, 100,",
                                     "angular: momentum,\n       kp: [0, 0, 0,");
  EXPECT_EQ(momentum.controller.tasks.front().com_angular, wbc::ComAngular::kMomentum);
  std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {"angular: base_orientation,", "angular: momentum,", "kp"},
      {"angular: base_orientation,", "angular: sideways,", "angular"},
      {"type: wheels,", "type: wheels, angular: momentum,", "angular"},
  };
  // The removed eq. (27) torque path: refused with the reason, not as an unknown key.
  bad.emplace_back("  friction_mu: 0.6\n",
                   "  friction_mu: 0.6\n  wheel_impedance: {enabled: true}\n", "wheels task");
  for (const auto& [from, to, key] : bad) {
    try {
      load(from, to);
      ADD_FAILURE() << to << " was accepted";
    } catch (const wbc::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("com_angular.yaml:"), std::string::npos) << e.what();
    }
  }
}

// controller.hand_force (docs/configuration.md; wbc/controller/hand_force.h): the shipped values,
// every key reaching its field, bad values and unknown keys refused naming the key.
TEST(ControllerKeys, HandForce) {
  const wbc::HandForceParams shipped = wbcd::LoadConfig(kConfig).controller.hand_force;
  EXPECT_EQ(shipped.force_gain, 0.1);
  EXPECT_EQ(shipped.force_integral_gain, 1.0);
  EXPECT_EQ(shipped.normal_damping, 20.0);
  EXPECT_EQ(shipped.filter_time_s, 0.005);
  EXPECT_EQ(shipped.max_force_n, 50.0);
  EXPECT_EQ(shipped.max_normal_accel_m_s2, 5.0);
  EXPECT_EQ(shipped.contact_offset_m, 0.04);
  const wbc::HandForceParams set =
      wbcd::LoadConfig(
          kConfig, nullptr,
          {"controller.hand_force.force_gain=0.2", "controller.hand_force.force_integral_gain=3",
           "controller.hand_force.normal_damping=10", "controller.hand_force.filter_time_s=0.01",
           "controller.hand_force.max_force_n=80", "controller.hand_force.max_normal_accel_m_s2=2",
           "controller.hand_force.contact_offset_m=0"})
          .controller.hand_force;
  EXPECT_EQ(set.force_gain, 0.2);
  EXPECT_EQ(set.force_integral_gain, 3.0);
  EXPECT_EQ(set.normal_damping, 10.0);
  EXPECT_EQ(set.filter_time_s, 0.01);
  EXPECT_EQ(set.max_force_n, 80.0);
  EXPECT_EQ(set.max_normal_accel_m_s2, 2.0);
  EXPECT_EQ(set.contact_offset_m, 0.0);
  for (const auto& [override_text, part] : std::vector<std::pair<std::string, std::string>>{
           {"controller.hand_force.force_gain=-0.1", "controller.hand_force.force_gain: -0.1"},
           {"controller.hand_force.max_force_n=1e6", "controller.hand_force.max_force_n"},
           {"controller.hand_force.filter_time_s=.nan", "controller.hand_force.filter_time_s"},
           {"controller.hand_force.contact_offset_m=2", "controller.hand_force.contact_offset_m"},
           {"controller.hand_force.gain=1", "controller.hand_force.gain"}}) {
    ExpectOverrideRefused(override_text, {part});
  }
}

// controller.hand_load (docs/configuration.md; wbc/controller/hand_load.h): the shipped values,
// every key reaching its field, bad values and unknown keys refused naming the key.
TEST(ControllerKeys, HandLoad) {
  const wbc::HandLoadParams shipped = wbcd::LoadConfig(kConfig).controller.hand_load;
  EXPECT_EQ(shipped.force_gain, 200.0);
  EXPECT_EQ(shipped.moment_gain, 0.5);
  EXPECT_EQ(shipped.max_force_n, 40.0);
  EXPECT_EQ(shipped.max_moment_nm, 4.0);
  EXPECT_EQ(shipped.learn_max_error_m, 0.05);
  EXPECT_EQ(shipped.learn_max_rotation_rad, 0.5);
  EXPECT_EQ(shipped.learn_min_limit_distance_rad, 0.1);
  const wbc::HandLoadParams set =
      wbcd::LoadConfig(
          kConfig, nullptr,
          {"controller.hand_load.force_gain=0", "controller.hand_load.moment_gain=1",
           "controller.hand_load.max_force_n=20", "controller.hand_load.max_moment_nm=2",
           "controller.hand_load.learn_max_error_m=0.1",
           "controller.hand_load.learn_max_rotation_rad=0.2",
           "controller.hand_load.learn_min_limit_distance_rad=0.3"})
          .controller.hand_load;
  EXPECT_EQ(set.force_gain, 0.0);
  EXPECT_EQ(set.moment_gain, 1.0);
  EXPECT_EQ(set.max_force_n, 20.0);
  EXPECT_EQ(set.max_moment_nm, 2.0);
  EXPECT_EQ(set.learn_max_error_m, 0.1);
  EXPECT_EQ(set.learn_max_rotation_rad, 0.2);
  EXPECT_EQ(set.learn_min_limit_distance_rad, 0.3);
  for (const auto& [override_text, part] : std::vector<std::pair<std::string, std::string>>{
           {"controller.hand_load.force_gain=-1", "controller.hand_load.force_gain: -1"},
           {"controller.hand_load.moment_gain=.nan", "controller.hand_load.moment_gain"},
           {"controller.hand_load.max_force_n=1e4", "controller.hand_load.max_force_n"},
           {"controller.hand_load.max_moment_nm=-2", "controller.hand_load.max_moment_nm"},
           {"controller.hand_load.learn_max_error_m=2", "controller.hand_load.learn_max_error_m"},
           {"controller.hand_load.gain=1", "controller.hand_load.gain"}}) {
    ExpectOverrideRefused(override_text, {part});
  }
}

// --set reaches a list entry by its name or its index (common/yaml_overrides.h): what
// scripts/missions uses to give the weighted baseline its posture weight (docs/results.md).
TEST(Overrides, ReachTaskEntriesByNameAndIndex) {
  const auto posture_weight = [](const wbcd::Config& c) {
    for (const wbc::TaskConfig& t : c.controller.tasks) {
      if (t.name == "posture") return t.weight(0);
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(
      posture_weight(wbcd::LoadConfig(kConfig, nullptr, {"controller.tasks.posture.weight=1e-6"})),
      1e-6);
  EXPECT_DOUBLE_EQ(
      posture_weight(wbcd::LoadConfig(kConfig, nullptr, {"controller.tasks[3].weight=0.5"})), 0.5);
  EXPECT_DOUBLE_EQ(posture_weight(wbcd::LoadConfig(kConfig)), 0.01);  // the file's, untouched
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"controller.tasks.nosuch.weight=1", "has no entry named 'nosuch'"},
      {"controller.tasks[4].weight=1", "has 4 entries (no [4])"},
      {"controller.tasks.posture.nosuch=1", "has no key controller.tasks.posture.nosuch"},
      {"controller.tasks[99999999999].weight=1", "bad list index"},
  };
  for (const auto& [assignment, why] : bad)
    ExpectOverrideRefused(assignment, {why, "--set " + assignment});
  // A value out of range is the reader's error at the key's line, as for any other key.
  try {
    wbcd::LoadConfig(kConfig, nullptr, {"controller.tasks.posture.weight=0"});
    ADD_FAILURE() << "a zero weight was accepted";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wbcd.yaml:"), std::string::npos) << e.what();
  }
}

// The shipped configuration puts the state on its own port (docs/daemon.md, "LCM URLs"); a file
// without state_url has one URL for both; two URLs are refused unless both are udpm.
TEST(LcmKeys, StateUrlIsItsOwnPortAndOnlyUdpmMaySplit) {
  const wbcd::Config c = wbcd::LoadConfig(kConfig);
  EXPECT_EQ(c.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.lcm.state_url, "udpm://239.255.76.67:7668?ttl=0");
  const wbcd::Config same = wbcd::LoadConfig(kConfig, nullptr, {"lcm.state_url=" + c.lcm.url});
  EXPECT_EQ(same.lcm.state_url, same.lcm.url);
  for (const std::string& bad :
       {std::string("lcm.url=memq://"), std::string("lcm.state_url=tcp://x")}) {
    try {
      wbcd::LoadConfig(kConfig, nullptr, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const wbc::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("state_url"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("wbcd.yaml:"), std::string::npos) << e.what();
    }
  }
}

class BrokenYaml : public ::testing::TestWithParam<wbcd::test::BadCase> {};

TEST_P(BrokenYaml, GivesItsOwnErrorWithFileAndLine) {
  const wbcd::test::BadCase& c = GetParam();
  try {
    wbcd::LoadConfigAndModel(kBadDir + c.file);
    FAIL() << c.file << " loaded without error";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.expected), std::string::npos) << "got: " << what;
  } catch (const std::exception& e) {
    FAIL() << c.file << ": not a ConfigError: " << e.what();
  }
}

std::vector<wbcd::test::BadCase> YamlCases() {
  return wbcd::test::BadCasesWithExtension(kBadDir + "manifest.txt", ".yaml");
}

std::string CaseName(const ::testing::TestParamInfo<wbcd::test::BadCase>& info) {
  return wbcd::test::BadCaseName(info.param);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BrokenYaml, ::testing::ValuesIn(YamlCases()), CaseName);

TEST(BrokenYamlCorpus, HasAtLeastFifteenDistinctFaults) { EXPECT_GE(YamlCases().size(), 15u); }

TEST(BrokenYamlCorpus, ErrorsNameTheYamlFileAndALine) {
  for (const auto& c : YamlCases()) {
    if (c.file == "missing_urdf.yaml") continue;  // names the URDF it could not open
    try {
      wbcd::LoadConfigAndModel(kBadDir + c.file);
    } catch (const wbc::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.file), std::string::npos) << what;
      if (c.file != "empty.yaml") {
        EXPECT_TRUE(std::regex_search(what, std::regex(c.file + ":[0-9]+"))) << "no line: " << what;
      }
    }
  }
}

// The arm root is checked by the model loader (it groups the bodies), but a bad name is the
// configuration's error: it names wbcd.yaml, the key's line and the key, not the URDF alone.
TEST(ArmRootJoint, BadNameIsTheYamlFilesErrorAtTheKeysLine) {
  const std::string file = kBadDir + "bad_arm_root_joint.yaml";
  try {
    wbcd::LoadConfigAndModel(file);
    FAIL() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ":14: robot.arm_root_joint: 'arm_0' is not a "
                                                 "movable joint of ",
                                          0),
              0u)
        << e.what();
  }
  // The same through an override: the value is the override's, the line the key's in the file.
  try {
    wbcd::LoadConfigAndModel(kConfig, nullptr, {"robot.arm_root_joint=lf_foot"});
    FAIL() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_TRUE(std::regex_search(
        e.what(), std::regex("wbcd\\.yaml:[0-9]+: robot\\.arm_root_joint: 'lf_foot' is not a")))
        << e.what();
  }
}

TEST(ArmRootJoint, UrdfErrorsStayTheUrdfs) {
  // missing_urdf.yaml names a URDF that does not exist: the loader's error, not the arm root's.
  try {
    wbcd::LoadConfigAndModel(kBadDir + "missing_urdf.yaml");
    FAIL() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_robot.urdf: cannot open URDF file"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("arm_root_joint"), std::string::npos) << e.what();
  }
}

}  // namespace
