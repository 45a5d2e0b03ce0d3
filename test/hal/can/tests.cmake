# Transport tests (hal/can).
