# sensor model tests (hal-sim)
