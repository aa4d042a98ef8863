"""The simulated world: JSBSim stepped by the flight loop, with the failures, wind and threats
of the scenario's timeline injected into it, and the truth (exposure flown) it keeps."""
