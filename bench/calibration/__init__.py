"""Calibrations flown in closed loop (aircraft, autopilot and guidance together), whose results
the planner's performance models read: `turbulence` (what turbulence costs)."""
