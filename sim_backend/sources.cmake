# The Bullet simulation backend (issue 3: the btMultiBody builder). Paths relative to sim_backend/.
list(APPEND SIM_BACKEND_SOURCES
  multibody_builder.cc
)
