# Rigid-body dynamics of the floating-base tree (docs/dynamics.md). Paths relative to wbc/.
list(APPEND WBC_DYNAMICS_SOURCES
  dynamics/workspace.cc
  dynamics/kinematics.cc
  dynamics/configuration.cc
  dynamics/crba.cc
  dynamics/mass_matrix_ltl.cc
  dynamics/rnea.cc
  dynamics/jacobians.cc
  dynamics/wheel_contact.cc
  dynamics/centroidal.cc
  dynamics/energy.cc
  dynamics/tick_dynamics.cc
  dynamics/standing_posture.cc
)
