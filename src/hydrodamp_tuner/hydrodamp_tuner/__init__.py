"""Extremum-seeking, non-model-based tuner of the damping controller's gain schedule."""
