"""Rehabilitation courses: one patient's sessions over weeks, simulated session by session."""
