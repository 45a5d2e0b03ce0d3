# The Bullet simulation backend: the btMultiBody builder, the world and the backend
# (docs/simulation.md).
# Paths relative to sim_backend/.
list(APPEND SIM_BACKEND_SOURCES
  multibody_builder.cc
  sim_world.cc
  sim_world_contacts.cc
  world_objects.cc
  door.cc
  sensor_model.cc
  sim_backend.cc
  closed_loop.cc
  scenario.cc
  standing_robot.cc
)
