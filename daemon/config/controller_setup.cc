#include "daemon/config/controller_setup.h"

namespace wbcd {

wbc::ControllerSetup ControllerSetupFrom(const Config& c) {
  wbc::ControllerSetup s;
  s.config = c.controller;
  s.wheel_radius_m = c.robot.wheel_radius_m;
  s.end_effector_frame = c.robot.end_effector_frame;
  s.control_period_s = c.control_period_s;
  s.damping_nms = c.safety.joint_damping_nms;
  return s;
}

}  // namespace wbcd
