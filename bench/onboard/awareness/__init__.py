"""Situation awareness (README "In flight", and this folder's README.md): simulated sensors,
a Kalman filter on fuel and leak rate, a thrust-deficit estimate and latched alarms with
persistence."""

from bench.onboard.awareness.monitor import Awareness
from bench.onboard.awareness.settings import (
    AwarenessSettings,
    EstimateBandSettings,
    FuelFilterSettings,
    LeakFitSettings,
    PowerSettings,
    SensorSpecs,
    Thresholds,
)
from bench.onboard.awareness.types import ALARM_KINDS, Alarm, AlarmKind, Estimate, Truth

__all__ = ["ALARM_KINDS", "Alarm", "AlarmKind", "Awareness", "AwarenessSettings", "Estimate",
           "EstimateBandSettings", "FuelFilterSettings", "LeakFitSettings", "PowerSettings",
           "SensorSpecs", "Thresholds", "Truth"]
