"""Exceptions of the aircraft layer; messages name the thing, the value and the limit.

The aircraft's own tree: no other layer's error inherits from it, and which exit code each
class means is decided by the bench (`bench.errors.exit_code_of`), not here."""


class AircraftError(Exception):
    """Base of every error raised by the aircraft layer."""


class InputError(AircraftError):
    """Bad input from the user: unknown model, missing file, impossible condition."""


class ModelLoadError(InputError):
    """The JSBSim model could not be found or loaded."""


class InitialConditionError(InputError):
    """An initial condition is outside what the model can represent."""


class PropertyError(InputError):
    """A property name is not in the model's catalogue, or is read-only."""


class TrimFailure(AircraftError):
    """No steady flight exists (or was found) at the requested point."""


class SimulationDiverged(AircraftError):
    """The simulation produced a non-finite or physically impossible state."""


class PerformanceTableError(InputError):
    """The performance table is missing, stale or malformed."""
