"""Units of the model (L0 = 150 um, t0 = 1 s, M0 = 1 kg)."""

# Stress units per MPa. Mirrors `mpa` in solver/scene/paper_parameters.hpp (a test checks that
# the two agree); the C++ is the definition.
MPA_TO_MODEL = 150.0
