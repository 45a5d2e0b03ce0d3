// Builds a wbc::Model from URDF text. urdfdom (the ROS parser, liburdfdom-dev) reads the model;
// TinyXML, which urdfdom itself parses with, is read first for what urdfdom does not keep:
// the line of every element (for error messages) and the declaration order of the joints
// (urdfdom stores joints in a name-sorted map, and the joint order of wbcd is the URDF's).

#include <tinyxml.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>

#include "wbc/errors.h"
#include "wbc/model.h"

namespace wbc {
namespace {

// Relative tolerance on the principal moments for the positive-definiteness and triangle
// inequality checks: Bullet (btMultiBody) zeroes inertias that break the triangle inequality.
constexpr double kInertiaTolerance = 1e-9;

// What the loader accepts (docs/robot-model.md, "What the loader refuses"). Sanity bounds that
// catch a corrupt or mistyped file before its numbers reach the dynamics, not design limits:
//  - size: config/towrisir.urdf is 12 KB and a URDF that names its meshes by file stays well
//    under 1 MiB; 16 MiB bounds TinyXML's DOM (several times the text) and the parse time.
constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;
//  - element depth (<robot> = 1): the deepest URDF element is at 5 (robot/link/visual/geometry/
//    mesh), extensions such as <gazebo> plugins add a few. TinyXML (for us and inside urdfdom)
//    recurses once per level: a 50 000-deep file overflows the 8 MiB stack and 20 000 levels take
//    seconds (4.6 s at -O2), so the depth is counted on the raw text before any parser runs; 64
//    leaves ample room.
constexpr int kMaxElementDepth = 64;
//  - an origin farther than 1 km [m] from its frame: TowrISIR spans 1.06 m. Far beyond, the
//    products of the dynamics (m |c|^2) swamp the body-scale terms, and the simulation
//    overflows (an inertial origin of 1e200 m broke the closed loop at its first tick).
constexpr double kMaxOriginDistanceM = 1e3;
//  - an rpy angle beyond one turn [rad] (2 pi = 6.283, rounded up so that a written-out 2 pi
//    passes): most likely degrees.
constexpr double kMaxAngleRad = 6.3;
//  - an axis component [-] above 1e6: the norm of three such components stays far from
//    overflow, so the normalized axis is exact; below 1e-9 the axis is zero.
constexpr double kMaxAxisComponent = 1e6;
constexpr double kMinAxisNorm = 1e-9;
//  - a body heavier than 10 t [kg] (the robot is 90 kg) or an inertia entry above 1e4 kg m^2
//    (a 10 t solid sphere of 1.6 m radius; the trunk's largest is 2.6 kg m^2).
constexpr double kMaxMassKg = 1e4;
constexpr double kMaxInertiaKgM2 = 1e4;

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

enum class NumberStatus { kOk, kNotANumber, kNotFinite };

// One number as urdfdom reads it (urdf::strToDouble: the whole text, C locale, leading
// whitespace and a '+' sign allowed), with std::from_chars, which does not depend on the
// locale. nan, inf and values that overflow a double are kNotFinite.
NumberStatus ParseNumber(std::string_view text, double* value) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  if (text.size() > 1 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
  if (ec != std::errc() || ptr != end) return NumberStatus::kNotANumber;
  return std::isfinite(*value) ? NumberStatus::kOk : NumberStatus::kNotFinite;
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
    CheckSizeAndDepth();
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

  // Pass 0 (the raw text, before any XML parser): size and element depth (kMaxUrdfBytes,
  // kMaxElementDepth). A flat scan that follows TinyXML's tokens: comments end at "-->", CDATA
  // at "]]>", declarations, DOCTYPE and other "<!" or "<?" nodes at the next '>' (TinyXML's
  // unknown nodes), quoted attribute values may hold '>'. Where it reads the text differently
  // from TinyXML it counts more elements, never fewer; on an unterminated construct it stops and
  // leaves the syntax error to TinyXML, which does not parse past it either.
  void CheckSizeAndDepth() const {
    if (xml_.size() > kMaxUrdfBytes) {
      Fail(0, "the URDF is larger than the limit of " + std::to_string(kMaxUrdfBytes) +
                  " bytes (16 MiB)");
    }
    const std::string_view text(xml_);
    int line = 1;
    int depth = 0;
    std::size_t i = 0;
    // Moves i past `end` (counting lines); false if the text ends first.
    auto skip_past = [&](std::string_view end) {
      const std::size_t found = text.find(end, i);
      const std::size_t stop = found == std::string_view::npos ? text.size() : found + end.size();
      for (; i < stop; ++i) line += text[i] == '\n';
      return found != std::string_view::npos;
    };
    while (i < text.size()) {
      if (text[i] != '<') {
        line += text[i] == '\n';
        ++i;
        continue;
      }
      const std::string_view rest = text.substr(i);
      const unsigned char next = rest.size() > 1 ? static_cast<unsigned char>(rest[1]) : 0;
      if (rest.substr(0, 4) == "<!--") {
        if (!skip_past("-->")) return;
      } else if (rest.substr(0, 9) == "<![CDATA[") {
        if (!skip_past("]]>")) return;
      } else if (next == '/') {
        if (!skip_past(">")) return;
        if (depth > 0) --depth;
      } else if (!(std::isalpha(next) || next == '_' || next >= 127)) {
        if (!skip_past(">")) return;  // "<?", "<!" and TinyXML's other unknown nodes
      } else {
        ++depth;
        if (depth > kMaxElementDepth) {
          Fail(line, "elements nested deeper than " + std::to_string(kMaxElementDepth) +
                         " levels (<robot> is level 1)");
        }
        char quote = 0;
        char previous = 0;
        for (++i; i < text.size(); ++i) {
          const char c = text[i];
          line += c == '\n';
          if (quote != 0) {
            if (c == quote) quote = 0;
          } else if (c == '"' || c == '\'') {
            quote = c;
          } else if (c == '>') {
            break;
          }
          previous = c;
        }
        if (i == text.size()) return;
        ++i;
        if (previous == '/') --depth;  // <element ... />
      }
    }
  }

  // A number attribute of `e` (false when absent); what = "link 'x': <mass value>".
  bool NumberAttribute(const TiXmlElement* e, const char* key, const std::string& what,
                       double* value) const {
    const char* text = e->Attribute(key);
    if (text == nullptr) return false;
    switch (ParseNumber(text, value)) {
      case NumberStatus::kOk:
        return true;
      case NumberStatus::kNotANumber:
        Fail(e->Row(), what + " '" + text + "' is not a number");
      case NumberStatus::kNotFinite:
        break;
    }
    Fail(e->Row(), what + " '" + text + "' is not a finite number");
  }

  // An "x y z" attribute of `e` (false when absent), split at spaces as urdfdom does
  // (urdf::Vector3::init); what = "joint 'x': <origin xyz>".
  bool VectorAttribute(const TiXmlElement* e, const char* key, const std::string& what,
                       Eigen::Vector3d* v) const {
    const char* text = e->Attribute(key);
    if (text == nullptr) return false;
    const std::string_view all(text);
    int count = 0;
    std::size_t start = 0;
    while (start <= all.size()) {
      const std::size_t space = std::min(all.find(' ', start), all.size());
      const std::string_view piece = all.substr(start, space - start);
      start = space + 1;
      if (piece.empty()) continue;
      double value = 0.0;
      const NumberStatus status = ParseNumber(piece, &value);
      if (status == NumberStatus::kNotFinite) {
        Fail(e->Row(), what + " '" + text + "' has a component '" + std::string(piece) +
                           "' that is not a finite number");
      }
      if (status != NumberStatus::kOk || count == 3) {
        Fail(e->Row(), what + " '" + text + "' is not three numbers separated by spaces");
      }
      (*v)(count++) = value;
    }
    if (count != 3) {
      Fail(e->Row(), what + " '" + text + "' is not three numbers separated by spaces");
    }
    return true;
  }

  // The <origin> child of `parent`, if any: finite, xyz within kMaxOriginDistanceM, rpy within
  // kMaxAngleRad. owner = "link 'x': <inertial>" or "joint 'x':".
  void CheckOrigin(const TiXmlElement* parent, const std::string& owner) const {
    const TiXmlElement* origin = parent->FirstChildElement("origin");
    if (origin == nullptr) return;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (VectorAttribute(origin, "xyz", owner + " <origin xyz>", &v) &&
        v.norm() > kMaxOriginDistanceM) {
      std::ostringstream what;
      what << owner << " <origin xyz> '" << origin->Attribute("xyz") << "' is " << v.norm()
           << " m away, above the limit of " << kMaxOriginDistanceM << " m";
      Fail(origin->Row(), what.str());
    }
    if (VectorAttribute(origin, "rpy", owner + " <origin rpy>", &v) &&
        v.cwiseAbs().maxCoeff() > kMaxAngleRad) {
      std::ostringstream what;
      what << owner << " <origin rpy> '" << origin->Attribute("rpy") << "' has an angle of "
           << v.cwiseAbs().maxCoeff() << " rad, above the limit of " << kMaxAngleRad
           << " rad (degrees for radians?)";
      Fail(origin->Row(), what.str());
    }
  }

  // A joint's numbers: origin, axis (finite, components within kMaxAxisComponent, not zero),
  // and the <limit> attributes (finite; their signs and order are checked in CheckLimits).
  void CheckJointNumbers(const TiXmlElement* e, const std::string& name) const {
    const std::string owner = "joint '" + name + "':";
    CheckOrigin(e, owner);
    if (const TiXmlElement* axis = e->FirstChildElement("axis")) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      if (VectorAttribute(axis, "xyz", owner + " <axis xyz>", &v)) {
        if (v.cwiseAbs().maxCoeff() > kMaxAxisComponent) {
          std::ostringstream what;
          what << owner << " <axis xyz> '" << axis->Attribute("xyz") << "' has a component of "
               << v.cwiseAbs().maxCoeff() << ", above the limit of " << kMaxAxisComponent
               << " (an axis is a direction)";
          Fail(axis->Row(), what.str());
        }
        if (v.norm() < kMinAxisNorm) {
          Fail(axis->Row(), "joint '" + name + "' has a zero or invalid <axis> '" +
                                axis->Attribute("xyz") + "'");
        }
      }
    }
    if (const TiXmlElement* limit = e->FirstChildElement("limit")) {
      double value = 0.0;
      for (const char* key : {"lower", "upper", "effort", "velocity"}) {
        NumberAttribute(limit, key, owner + " <limit " + key + ">", &value);
      }
    }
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
      CheckLinkNumbers(e, name);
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
      CheckJointNumbers(e, j.name);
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

  // What urdfdom would reject without a line number (an <inertial> without a numeric <mass> or
  // <inertia>, a number it cannot read) and what it would accept but the model cannot use (a
  // non-finite number, a mass above kMaxMassKg, an inertia entry above kMaxInertiaKgM2, an
  // origin out of bounds), here so that the message names the line. Also the origins of
  // <visual> and <collision>, which urdfdom reads too. The sign of the mass and the
  // positive-definiteness of the inertia are checked in LinkInertia.
  void CheckLinkNumbers(const TiXmlElement* link, const std::string& name) const {
    const std::string owner = "link '" + name + "':";
    for (const char* child : {"visual", "collision"}) {
      for (const TiXmlElement* e = link->FirstChildElement(child); e != nullptr;
           e = e->NextSiblingElement(child)) {
        CheckOrigin(e, owner + " <" + child + ">");
      }
    }
    const TiXmlElement* inertial = link->FirstChildElement("inertial");
    if (inertial == nullptr) return;
    CheckOrigin(inertial, owner + " <inertial>");
    const TiXmlElement* mass = inertial->FirstChildElement("mass");
    double value = 0.0;
    if (mass == nullptr) {
      Fail(inertial->Row(), owner + " <inertial> has no <mass>");
    }
    if (mass->Attribute("value") == nullptr ||
        ParseNumber(mass->Attribute("value"), &value) == NumberStatus::kNotANumber) {
      Fail(mass->Row(), owner + " <mass value> is missing or not a number");
    }
    NumberAttribute(mass, "value", owner + " <mass value>", &value);
    if (value > kMaxMassKg) {
      std::ostringstream what;
      what << owner << " <mass value> " << value << " kg is above the limit of " << kMaxMassKg
           << " kg";
      Fail(mass->Row(), what.str());
    }
    const TiXmlElement* inertia = inertial->FirstChildElement("inertia");
    if (inertia == nullptr) {
      Fail(inertial->Row(), owner + " <inertial> has no <inertia>");
    }
    for (const char* key : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
      const std::string what = owner + " <inertia " + key + ">";
      if (inertia->Attribute(key) == nullptr ||
          ParseNumber(inertia->Attribute(key), &value) == NumberStatus::kNotANumber) {
        Fail(inertia->Row(), what + " is missing or not a number");
      }
      NumberAttribute(inertia, key, what, &value);
      if (std::abs(value) > kMaxInertiaKgM2) {
        std::ostringstream out;
        out << what << " " << value << " kg m^2 is above the limit of " << kMaxInertiaKgM2
            << " kg m^2 in magnitude";
        Fail(inertia->Row(), out.str());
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
      // Pass 1 bounded the components, so the norm neither overflows nor underflows; checked
      // again on urdfdom's numbers (its parser is not ours) and on the result.
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!axis.allFinite() || axis.norm() < kMinAxisNorm ||
          axis.cwiseAbs().maxCoeff() > kMaxAxisComponent ||
          std::abs(axis.normalized().norm() - 1.0) > 1e-12) {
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
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ConfigError(path + ": cannot open URDF file");
  // At most one byte more than the size limit is read: FromUrdfString refuses the text then,
  // and a huge (or endless) file is never held in memory.
  std::string text;
  char buffer[65536];
  while (text.size() <= kMaxUrdfBytes && file.read(buffer, sizeof buffer).gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(file.gcount()));
  }
  if (file.bad()) throw ConfigError(path + ": cannot read URDF file");
  return FromUrdfString(text, path, arm_root_joint);
}

}  // namespace wbc
