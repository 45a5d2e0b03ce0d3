// Builds a wbc::Model from URDF text. urdfdom (the ROS parser, liburdfdom-dev) reads the model;
// TinyXML, which urdfdom itself parses with, is read first for what urdfdom does not keep:
// the line of every element (for error messages) and the declaration order of the joints
// (urdfdom stores joints in a name-sorted map, and the joint order of wbcd is the URDF's).

#include <tinyxml.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "wbc/errors.h"
#include "wbc/model.h"

namespace wbc {
namespace {

// Relative tolerance on the principal moments for the positive-definiteness and triangle
// inequality checks: Bullet (btMultiBody) zeroes inertias that break the triangle inequality.
constexpr double kInertiaTolerance = 1e-9;

struct XmlElement {
  std::string name;
  int line = 0;
};

struct XmlJoint : XmlElement {
  std::string type;
  std::string parent;
  std::string child;
};

// Collects urdfdom's console_bridge messages so that its errors end up in our exception.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

class ScopedOutputCapture {
 public:
  explicit ScopedOutputCapture(CapturingOutputHandler* handler) {
    console_bridge::useOutputHandler(handler);
  }
  ~ScopedOutputCapture() { console_bridge::restorePreviousOutputHandler(); }
  ScopedOutputCapture(const ScopedOutputCapture&) = delete;
  ScopedOutputCapture& operator=(const ScopedOutputCapture&) = delete;
};

std::string Where(const std::string& source, int line) {
  std::ostringstream out;
  out << source;
  if (line > 0) out << ":" << line;
  return out.str();
}

RigidTransform ToTransform(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return RigidTransform(q.normalized().toRotationMatrix(),
                        Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

}  // namespace

// Friend of Model: the only code that writes a Model's members.
class UrdfLoader {
 public:
  UrdfLoader(const std::string& xml, const std::string& source, const std::string& arm_root)
      : xml_(xml), source_(source), arm_root_(arm_root) {}

  Model Load() {
    ReadXmlStructure();
    ParseWithUrdfdom();
    BuildTree();
    AssignGroups();
    model_.Finalize();
    return std::move(model_);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw ConfigError(Where(source_, line) + ": " + what);
  }

  // Pass 1 (TinyXML): syntax, element lines, joint order, the single root.
  void ReadXmlStructure() {
    TiXmlDocument doc;
    doc.Parse(xml_.c_str());
    if (doc.Error()) {
      std::ostringstream what;
      what << "XML error at column " << doc.ErrorCol() << ": " << doc.ErrorDesc();
      Fail(doc.ErrorRow(), what.str());
    }
    const TiXmlElement* robot = doc.RootElement();
    if (robot == nullptr || std::string(robot->Value()) != "robot") {
      Fail(robot ? robot->Row() : 0, "the root element must be <robot>");
    }
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e != nullptr;
         e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (name == nullptr) Fail(e->Row(), "<link> without a name attribute");
      if (link_line_.count(name) != 0)
        Fail(e->Row(), std::string("link '") + name + "' defined twice");
      link_line_[name] = e->Row();
      link_order_.push_back({name, e->Row()});
      CheckInertialElement(e, name);
    }
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e != nullptr;
         e = e->NextSiblingElement("joint")) {
      XmlJoint j;
      j.line = e->Row();
      const char* name = e->Attribute("name");
      const char* type = e->Attribute("type");
      if (name == nullptr) Fail(j.line, "<joint> without a name attribute");
      j.name = name;
      if (type == nullptr) Fail(j.line, "joint '" + j.name + "' has no type attribute");
      j.type = type;
      const TiXmlElement* parent = e->FirstChildElement("parent");
      const TiXmlElement* child = e->FirstChildElement("child");
      if (parent == nullptr || parent->Attribute("link") == nullptr) {
        Fail(j.line, "joint '" + j.name + "' has no <parent link=...>");
      }
      if (child == nullptr || child->Attribute("link") == nullptr) {
        Fail(j.line, "joint '" + j.name + "' has no <child link=...>");
      }
      j.parent = parent->Attribute("link");
      j.child = child->Attribute("link");
      if (j.type == "floating" || j.type == "planar") {
        Fail(j.line, "joint '" + j.name + "' has unsupported type '" + j.type +
                         "' (supported: revolute, continuous, prismatic, fixed; the floating "
                         "base is implicit at the root link)");
      }
      if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" &&
          j.type != "fixed") {
        Fail(j.line, "joint '" + j.name + "' has unknown type '" + j.type + "'");
      }
      for (const std::string& link : {j.parent, j.child}) {
        if (link_line_.count(link) == 0) {
          Fail(j.line, "joint '" + j.name + "' refers to undefined link '" + link + "'");
        }
      }
      if (joint_line_.count(j.name) != 0) Fail(j.line, "joint '" + j.name + "' defined twice");
      if ((j.type == "revolute" || j.type == "prismatic") &&
          e->FirstChildElement("limit") == nullptr) {
        Fail(j.line, "joint '" + j.name + "' has no <limit> (a " + j.type +
                         " joint needs lower, upper, effort and velocity)");
      }
      joint_line_[j.name] = j.line;
      joints_.push_back(j);
    }
    if (link_order_.empty()) Fail(robot->Row(), "the robot has no <link>");
    std::map<std::string, std::string> parent_joint_of_link;
    for (const XmlJoint& j : joints_) {
      if (parent_joint_of_link.count(j.child) != 0) {
        Fail(j.line, "link '" + j.child + "' is the child of two joints ('" +
                         parent_joint_of_link[j.child] + "' and '" + j.name + "')");
      }
      parent_joint_of_link[j.child] = j.name;
    }
    std::vector<std::string> roots;
    for (const XmlElement& link : link_order_) {
      if (parent_joint_of_link.count(link.name) == 0) roots.push_back(link.name);
    }
    if (roots.size() != 1) {
      std::string list;
      for (const std::string& r : roots) list += (list.empty() ? "" : ", ") + r;
      Fail(robot->Row(), "no single root link: " + std::to_string(roots.size()) +
                             " links have no parent joint (" + list + ")");
    }
    root_ = roots.front();
    robot_name_ = robot->Attribute("name") ? robot->Attribute("name") : "";
  }

  // What urdfdom would reject without a line number: an <inertial> without a numeric <mass> or
  // <inertia>. Checked here so that the message names the line.
  void CheckInertialElement(const TiXmlElement* link, const std::string& name) const {
    const TiXmlElement* inertial = link->FirstChildElement("inertial");
    if (inertial == nullptr) return;
    const TiXmlElement* mass = inertial->FirstChildElement("mass");
    double value = 0.0;
    if (mass == nullptr) {
      Fail(inertial->Row(), "link '" + name + "': <inertial> has no <mass>");
    }
    if (mass->QueryDoubleAttribute("value", &value) != TIXML_SUCCESS) {
      Fail(mass->Row(), "link '" + name + "': <mass value> is missing or not a number");
    }
    const TiXmlElement* inertia = inertial->FirstChildElement("inertia");
    if (inertia == nullptr) {
      Fail(inertial->Row(), "link '" + name + "': <inertial> has no <inertia>");
    }
    for (const char* key : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
      if (inertia->QueryDoubleAttribute(key, &value) != TIXML_SUCCESS) {
        Fail(inertia->Row(),
             "link '" + name + "': <inertia " + key + "> is missing or not a number");
      }
    }
  }

  // Pass 2 (urdfdom): the model itself.
  void ParseWithUrdfdom() {
    CapturingOutputHandler handler;
    {
      ScopedOutputCapture capture(&handler);
      urdf_ = urdf::parseURDF(xml_);
    }
    if (!urdf_) {
      Fail(0,
           "urdfdom rejected the model: " +
               (handler.messages().empty() ? std::string("no reason given") : handler.messages()));
    }
  }

  // Checks a link's <inertial> and returns it in the link frame.
  SpatialInertia LinkInertia(const std::string& link_name, bool required) const {
    const int line = link_line_.at(link_name);
    const urdf::LinkConstSharedPtr link = urdf_->getLink(link_name);
    if (!link->inertial) {
      if (required)
        Fail(line, "link '" + link_name + "' has no <inertial> (a moving body needs mass)");
      return SpatialInertia();
    }
    const urdf::Inertial& in = *link->inertial;
    if (!std::isfinite(in.mass) || in.mass <= 0.0) {
      std::ostringstream what;
      what << "link '" << link_name << "': mass " << in.mass << " kg is not positive";
      Fail(line, what.str());
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) Fail(line, "link '" + link_name + "': inertia has a non-finite entry");
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    const Eigen::Vector3d d = eig.eigenvalues();  // ascending
    const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
    if (d(0) <= kInertiaTolerance * scale) {
      std::ostringstream what;
      what << "link '" << link_name << "': inertia is not positive definite (principal moments "
           << d(0) << ", " << d(1) << ", " << d(2) << " kg m^2)";
      Fail(line, what.str());
    }
    if (d(2) > d(0) + d(1) + kInertiaTolerance * scale) {
      std::ostringstream what;
      what << "link '" << link_name << "': inertia violates the triangle inequality (principal "
           << "moments " << d(0) << " + " << d(1) << " < " << d(2) << " kg m^2)";
      Fail(line, what.str());
    }
    const RigidTransform X_LI = ToTransform(in.origin);
    return SpatialInertia(in.mass, Eigen::Vector3d::Zero(), I)
        .ExpressedIn(X_LI.rotation(), X_LI.translation());
  }

  void CheckLimits(const XmlJoint& xj, const urdf::Joint& joint, Body* body) const {
    if (!joint.limits) {
      Fail(xj.line, "joint '" + xj.name + "' has no <limit> (effort and velocity are required)");
    }
    const urdf::JointLimits& lim = *joint.limits;
    if (!(lim.effort > 0.0)) Fail(xj.line, "joint '" + xj.name + "': <limit effort> must be > 0");
    if (!(lim.velocity > 0.0))
      Fail(xj.line, "joint '" + xj.name + "': <limit velocity> must be > 0");
    body->limits.effort = lim.effort;
    body->limits.velocity = lim.velocity;
    if (joint.type != urdf::Joint::CONTINUOUS) {
      if (lim.lower > lim.upper) {
        std::ostringstream what;
        what << "joint '" << xj.name << "': limit lower " << lim.lower << " > upper " << lim.upper;
        Fail(xj.line, what.str());
      }
      body->limits.lower = lim.lower;
      body->limits.upper = lim.upper;
    }
  }

  // Pass 3: bodies in joint declaration order, fixed joints merged into their parents.
  void BuildTree() {
    // Where each link lives: its body and its pose in that body's frame.
    struct Placement {
      int body;
      RigidTransform X_BL;
    };
    std::map<std::string, Placement> placement;

    Body base;
    base.name = root_;
    base.urdf_line = link_line_.at(root_);
    base.inertia = LinkInertia(root_, /*required=*/true);
    model_.bodies_.push_back(base);
    placement[root_] = {0, RigidTransform::Identity()};

    for (const XmlJoint& xj : joints_) {
      auto parent_it = placement.find(xj.parent);
      if (parent_it == placement.end()) {
        Fail(xj.line, "joint '" + xj.name +
                          "' is declared before the joint that attaches its "
                          "parent link '" +
                          xj.parent +
                          "' (the declaration order is the joint "
                          "order and must go from the root outwards)");
      }
      const urdf::JointConstSharedPtr joint = urdf_->getJoint(xj.name);
      const Placement parent = parent_it->second;
      const RigidTransform X_BJ =
          parent.X_BL * ToTransform(joint->parent_to_joint_origin_transform);
      if (xj.type == "fixed") {
        Body& host = model_.bodies_[static_cast<std::size_t>(parent.body)];
        const SpatialInertia child = LinkInertia(xj.child, /*required=*/false);
        host.inertia =
            host.inertia.Combined(child.ExpressedIn(X_BJ.rotation(), X_BJ.translation()));
        placement[xj.child] = {parent.body, X_BJ};
        model_.frames_.push_back({xj.child, parent.body, X_BJ});
        continue;
      }
      Body body;
      body.name = xj.child;
      body.urdf_line = link_line_.at(xj.child);
      body.parent = parent.body;
      body.joint_name = xj.name;
      body.X_PJ = X_BJ;
      body.joint_type = xj.type == "revolute"     ? JointType::kRevolute
                        : xj.type == "continuous" ? JointType::kContinuous
                                                  : JointType::kPrismatic;
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-9) {
        Fail(xj.line, "joint '" + xj.name + "' has a zero or invalid <axis>");
      }
      body.axis_B = axis.normalized();
      CheckLimits(xj, *joint, &body);
      body.inertia = LinkInertia(xj.child, /*required=*/true);
      const int index = static_cast<int>(model_.bodies_.size());
      model_.bodies_.push_back(body);
      placement[xj.child] = {index, RigidTransform::Identity()};
    }
    model_.name_ = robot_name_;
    model_.source_ = source_;
  }

  void AssignGroups() {
    if (arm_root_.empty()) return;
    const int arm_root = model_.FindJoint(arm_root_);
    if (arm_root < 0) {
      Fail(0, "the arm root joint '" + arm_root_ + "' is not a movable joint of the URDF");
    }
    // Parents precede children, so one forward sweep marks the whole subtree.
    for (std::size_t i = 1; i < model_.bodies_.size(); ++i) {
      Body& b = model_.bodies_[i];
      const bool in_arm =
          static_cast<int>(i) == arm_root ||
          model_.bodies_[static_cast<std::size_t>(b.parent)].group == BodyGroup::kArm;
      b.group = in_arm ? BodyGroup::kArm : BodyGroup::kQuadruped;
    }
  }

  const std::string& xml_;
  std::string source_;
  std::string arm_root_;
  std::string robot_name_;
  std::string root_;
  std::map<std::string, int> link_line_;
  std::map<std::string, int> joint_line_;
  std::vector<XmlElement> link_order_;
  std::vector<XmlJoint> joints_;
  urdf::ModelInterfaceSharedPtr urdf_;
  Model model_;
};

Model Model::FromUrdfString(const std::string& xml, const std::string& source_name,
                            const std::string& arm_root_joint) {
  return UrdfLoader(xml, source_name, arm_root_joint).Load();
}

Model Model::FromUrdfFile(const std::string& path, const std::string& arm_root_joint) {
  std::ifstream file(path);
  if (!file) throw ConfigError(path + ": cannot open URDF file");
  std::ostringstream text;
  text << file.rdbuf();
  return FromUrdfString(text.str(), path, arm_root_joint);
}

}  // namespace wbc
