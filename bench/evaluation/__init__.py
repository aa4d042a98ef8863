"""The flight judged after the fact: planned against flown by plan segment, the outcome along
the flown track, and the run's checks, all functions of the flight record."""
