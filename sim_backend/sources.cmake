# The Bullet simulation backend: the btMultiBody builder, the world and the backend, a pure
# hal::Backend (docs/simulation.md); what runs a mission against it is scenario/'s.
# Paths relative to sim_backend/.
list(APPEND SIM_BACKEND_SOURCES
  multibody_builder.cc
  sim_world.cc
  sim_world_contacts.cc
  world_objects.cc
  terrain.cc
  plant.cc
  door.cc
  sensor_model.cc
  sim_backend.cc
)
