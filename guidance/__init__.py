"""Guidance laws: lateral path following, vertical profile, speed and time-keeping."""
