# Paths relative to planner/.
list(APPEND PLANNER_SOURCES
  drive_profile.cc
  arm_ik.cc
  door_plan.cc
  path_timing.cc
  wall_plan.cc
  mission.cc
)
