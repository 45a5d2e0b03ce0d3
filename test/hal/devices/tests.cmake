# Device profile tests (hal/devices, and the rig's device emulations in sim_backend/rig).
