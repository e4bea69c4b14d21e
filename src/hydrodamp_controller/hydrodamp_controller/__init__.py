"""Gain-scheduled pressure-feedback damping controller (H10) with a safety supervisor."""
