#include "wbc/model.h"

namespace wbc {

const char* ToString(JointType type) {
  switch (type) {
    case JointType::kFloating:
      return "floating";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

void Model::Finalize() {
  nq_ = 7;
  nv_ = 6;
  total_mass_ = 0.0;
  quadruped_mass_ = 0.0;
  quadruped_bodies_.clear();
  arm_bodies_.clear();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    if (i == 0) {
      b.q_index = 0;
      b.v_index = 0;
    } else {
      b.q_index = nq_++;
      b.v_index = nv_++;
    }
    total_mass_ += b.inertia.mass();
    if (b.group == BodyGroup::kQuadruped) {
      quadruped_mass_ += b.inertia.mass();
      quadruped_bodies_.push_back(static_cast<int>(i));
    } else {
      arm_bodies_.push_back(static_cast<int>(i));
    }
  }
}

int Model::FindBody(const std::string& name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Model::FindJoint(const std::string& joint_name) const {
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    if (bodies_[i].joint_name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

int Model::FindFrame(const std::string& name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Model::JointNames() const {
  std::vector<std::string> names;
  for (std::size_t i = 1; i < bodies_.size(); ++i) names.push_back(bodies_[i].joint_name);
  return names;
}

namespace {
template <typename Getter>
Eigen::VectorXd Collect(const std::vector<Body>& bodies, Getter get) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(bodies.size()) - 1);
  for (std::size_t i = 1; i < bodies.size(); ++i)
    out(static_cast<Eigen::Index>(i) - 1) = get(bodies[i]);
  return out;
}
}  // namespace

Eigen::VectorXd Model::JointLowerLimits() const {
  return Collect(bodies_, [](const Body& b) { return b.limits.lower; });
}
Eigen::VectorXd Model::JointUpperLimits() const {
  return Collect(bodies_, [](const Body& b) { return b.limits.upper; });
}
Eigen::VectorXd Model::JointVelocityLimits() const {
  return Collect(bodies_, [](const Body& b) { return b.limits.velocity; });
}
Eigen::VectorXd Model::JointEffortLimits() const {
  return Collect(bodies_, [](const Body& b) { return b.limits.effort; });
}

Eigen::VectorXd Model::NeutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq_);
  q(6) = 1.0;  // quaternion x y z w = 0 0 0 1
  return q;
}

}  // namespace wbc
