"""Situation awareness (README "In flight", and bench/awareness/README.md): simulated sensors,
a Kalman filter on fuel and leak rate, a thrust-deficit estimate and latched alarms with
persistence."""

from bench.awareness.monitor import Awareness
from bench.awareness.settings import (
    AwarenessSettings,
    FuelFilterSettings,
    LeakFitSettings,
    PowerSettings,
    SensorSpecs,
    Thresholds,
)
from bench.awareness.types import ALARM_KINDS, Alarm, Estimate, Truth

__all__ = ["ALARM_KINDS", "Alarm", "Awareness", "AwarenessSettings", "Estimate",
           "FuelFilterSettings", "LeakFitSettings", "PowerSettings", "SensorSpecs", "Thresholds",
           "Truth"]
