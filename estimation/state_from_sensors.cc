#include "estimation/state_from_sensors.h"

namespace wbcd::estimation {

void StateFromSensors(const hal::State& s, Eigen::VectorXd* q, Eigen::VectorXd* v) noexcept {
  const int na = static_cast<int>(s.joint_position.size());
  q->head<3>() = s.base_position_W;
  q->segment<4>(3) = s.imu_orientation_WB.coeffs();  // x y z w
  q->tail(na) = s.joint_position;
  v->head<3>() = s.imu_angular_velocity_B;
  v->segment<3>(3) = s.imu_orientation_WB.conjugate() * s.base_velocity_W;
  v->tail(na) = s.joint_velocity;
}

}  // namespace wbcd::estimation
