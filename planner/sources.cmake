# Paths relative to planner/.
list(APPEND PLANNER_SOURCES
  drive_profile.cc
  arm_ik.cc
  door_plan.cc
  wall_plan.cc
  mission.cc
)
