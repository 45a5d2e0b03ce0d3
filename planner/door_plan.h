#pragma once
// The door mission's arm (paper sec. 4.1, Fig. 5a and 6(1c)): the robot drives past a hinged
// door beside its path; the end effector meets the door at contact_time_s, pushes it open while
// the robot passes, turning with the panel, then lets go and folds back.
//
// Door frame D: origin on the hinge axis, x_D along the panel from the hinge, z_D = world z; its
// yaw is closed_yaw_rad + angle. The robot is on the -y_D side and a positive angle opens the
// door away from it (sim_backend's door uses the same convention). The contact point is at
// contact_radius_m along x_D on the -y_D face; the end-effector frame (the centre of its sphere
// collider) sits ee_radius_m off the face, pointing its x axis into the panel (+y_D).
//
// Phases (t_c = contact_time_s):
//   drive    [0, t_c - settle - reach)     the initial pose carried along the path
//   reach    [.., t_c - settle)            blend, in the path frame, to the pre-contact pose
//   settle   [t_c - settle, t_c)           blend from the path frame to the door face: the
//                                          end effector stops in the world and the door comes
//                                          to it (no impact at 1 m/s)
//   push     [t_c, t_c + push)             the planned door angle rises 0 -> open_angle_rad
//                                          (minimum jerk) with the reference push_depth_m inside
//                                          the face, so the arm's impedance (eq. 28-29) presses
//   slide    [t_c + push, .. + slide)      along the face of the door held at open_angle_rad,
//                                          out to beyond its free edge (panel_length_m +
//                                          ee_radius_m + kEdgeClearanceM from the hinge), the
//                                          depth going to 0: the door is let go there, and it
//                                          closes inside the hand's radius
//   release  [.., .. + release)            blend from beyond the free edge to the retract pose
//                                          in the path frame: the pre-contact pose moved
//                                          retract_m towards the path at retract_x_rel_m ahead
//                                          of the base; the hand's orientation is the push's
//                                          last one over slide and release
//   drive    after                         the retract pose carried along the path
//
// Force (max_push_force_n > 0; docs/planner.md, "Force in the contact directions"): over the
// push the hand's force row bounds the push along the panel's normal (+y_D at the planned
// angle) to max_push_force_n, motion control in every direction below the bound.
//
// Timing: with times_at_speed_m_s = 0 the times above are the file's. With times_at_speed_m_s
// > 0 they are those of a drive at that cruise speed, and every phase boundary is moved to the
// time at which the actual drive is at the same place along the path
// (DriveProfile::SamePlaceTime): the hand meets the door with the base where it would have been,
// and every phase tied to the world (settle, push, slide, release) covers the same distance of
// the path, whatever the speed (docs/planner.md, "Phases placed along the path").

#include "planner/end_effector_plan.h"

namespace wbcd::planner {

/// Where the door is (the world's door, sim_backend/ and config/scenarios/door.yaml).
// The defaults are the simulated door's (sim_backend/world_objects.h, DoorParams); a scenario
// builds this from that one (scenario/scenario.h, DoorGeometryOf).
struct DoorGeometry {
  Eigen::Vector2d hinge_xy_m = Eigen::Vector2d(1.5, 0.8);  ///< hinge axis position in W [m]
  double closed_yaw_rad = -1.5707963267948966;             ///< panel direction when closed [rad]
  double panel_length_m = 0.8;                             ///< hinge to free edge [m]
  double thickness_m = 0.04;                               ///< [m]
};

struct DoorPlanParams {
  double contact_time_s = 7.0;        ///< the end effector meets the door [s]
  double contact_radius_m = 0.4;      ///< contact point's distance from the hinge [m]
  double height_m = 0.8;              ///< world z of the end effector at the door [m]
  double push_depth_m = 0.01;         ///< reference inside the face while pushing [m]
  double open_angle_rad = 0.75;       ///< planned door angle at the end of the push [rad]
  double reach_duration_s = 2.0;      ///< [s]
  double settle_duration_s = 0.6;     ///< [s]
  double push_duration_s = 0.9;       ///< [s]
  double slide_duration_s = 0.4;      ///< along the panel to beyond its free edge [s]
  double slide_end_angle_rad = 0.75;  ///< door angle at the slide's end, <= open_angle_rad [rad]
  double release_duration_s = 1.0;    ///< [s]
  double retract_m = 0.3;             ///< retract pose: this much nearer the path [m] ...
  double retract_x_rel_m = 0.2;       ///< ... and this far ahead of the planned base [m]
  double ee_radius_m = 0.04;          ///< radius of the end effector's sphere [m]
  double max_push_force_n = 0.0;      ///< bound of the push over the push phase; 0: none [N]
  /// The cruise speed the times above are written for [m/s]; 0: the times as given (Timing).
  double times_at_speed_m_s = 0.0;
};

class DoorPlan final : public EndEffectorPlan {
 public:
  /// Throws wbc::ConfigError if the phases overlap t = 0, the contact point is off the panel or
  /// (with times_at_speed_m_s) the drive never reaches the place of the contact.
  DoorPlan(const Path& path, const Pose& ee0_rel, const DoorGeometry& door,
           const DoorPlanParams& params);

  Pose At(double t) const noexcept override;
  int PhaseAt(double t) const noexcept override;
  std::vector<std::string> PhaseNames() const override;
  TimeWindow ContactWindow() const override;
  HandForceCommand ForceAt(double t) const noexcept override;

  /// The end-effector pose on the door at door angle `angle_rad` with the reference `depth_m`
  /// inside the face (world).
  Pose OnDoor(double angle_rad, double depth_m) const {
    return OnFace(angle_rad, p_.contact_radius_m, depth_m);
  }
  /// The same at `radius_m` from the hinge along the panel.
  Pose OnFace(double angle_rad, double radius_m, double depth_m) const;
  /// The planned door angle at t [rad].
  double PlannedAngle(double t) const;
  /// The phases' durations and contact time as run: the file's, or placed along the path.
  const DoorPlanParams& params() const { return p_; }

  /// How far beyond the free edge the slide takes the hand's sphere [m]: the closing panel's
  /// corner (at sqrt(L^2 + (thickness/2)^2) from the hinge, under 1 mm beyond L for the 4 cm
  /// panel) then passes inside the sphere with this margin.
  static constexpr double kEdgeClearanceM = 0.03;

 private:
  Path path_;
  Pose ee0_rel_;
  DoorGeometry door_;
  DoorPlanParams p_;
  Pose pre_contact_rel_;         // OnDoor(0, 0) relative to the planned base at t_c
  Pose retract_rel_;             // after the release, relative to the planned base
  double EdgeRadius() const;     // the slide's end from the hinge [m]
  Pose SlideAt(double s) const;  // the slide at blend fraction s in [0, 1] (world)
  Pose beyond_edge_;             // the slide's end (world): beyond the free edge, off the face
  double t_reach_ = 0.0, t_settle_ = 0.0, t_push_end_ = 0.0, t_slide_end_ = 0.0,
         t_release_end_ = 0.0;
};

}  // namespace wbcd::planner
