"""Simulated sessions: batch simulation, one session stepped set by set, per-set records."""
