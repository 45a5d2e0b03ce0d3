#pragma once
// The fixture of the ArmIk tests: TowrISIR from config/wbcd.yaml, its arm IK, and the arm's
// entries of the nominal posture (the start of every solve).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

#include "daemon/config/config.h"
#include "planner/arm_ik.h"

namespace wbcd::test {

class ArmIkFixture : public ::testing::Test {
 protected:
  ArmIkFixture()
      : robot_(wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml")),
        ik_(robot_.model, "arm_ee") {}
  Eigen::VectorXd NominalArm() const {
    Eigen::VectorXd q(ik_.num_arm_joints());
    for (int k = 0; k < q.size(); ++k) {
      q(k) = robot_.config.robot.nominal_posture(ik_.joint_index(k));
    }
    return q;
  }
  wbcd::LoadedRobot robot_;
  wbcd::planner::ArmIk ik_;
};

}  // namespace wbcd::test
