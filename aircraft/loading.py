"""How a total mass is loaded for the performance table: the nominal rule, and a given payload.

The payload point mass (x = 3.00 m) sits ahead of the fuel (the tanks' mean, x = 3.40 m), so at
one total mass the centre of gravity, hence the elevator trim and its drag, depends on how the
mass is split between payload and fuel. A steady trim sees the mass and the centre of gravity
only (it holds no rotation, so the inertia does not enter).
"""

from __future__ import annotations

from dataclasses import dataclass

EMPTY_MASS_KG = 512.0
NOMINAL_PAYLOAD_KG = 204.0
MIN_FUEL_KG = 5.0  # the engine must have fuel to run: no trim with empty tanks
MAX_PAYLOAD_KG = 400.0  # what the wrapper and the scenarios accept


def loading_for_mass(mass_kg: float) -> tuple[float, float]:
    """(fuel_kg, payload_kg) giving `mass_kg`: nominal payload while fuel allows, then less.
    The rule of the nominal table (the one every caller of `PerformanceTable()` gets)."""
    payload = min(NOMINAL_PAYLOAD_KG, mass_kg - EMPTY_MASS_KG - MIN_FUEL_KG)
    if payload < 0:
        raise ValueError(f"mass {mass_kg} kg is below empty mass + minimum fuel")
    return mass_kg - EMPTY_MASS_KG - payload, payload


@dataclass(frozen=True)
class Loading:
    """What goes into the model: fuel in the tanks (kg), the payload point mass (kg) and its
    (x, z) location in the structural frame (m; None = where the model puts it)."""

    fuel_kg: float
    payload_kg: float
    payload_location_m: tuple[float, float] | None = None


def cg_loading(mass_kg: float, payload_kg: float, *, payload_location_m: tuple[float, float],
               fuel_location_m: tuple[float, float], fuel_capacity_kg: float) -> Loading:
    """The loading with total mass `mass_kg` and the centre of gravity of `payload_kg` of payload
    with the rest, mass - empty - payload, as fuel.

    When the tanks can hold that fuel (MIN_FUEL_KG up to `fuel_capacity_kg`) it is exactly that
    loading. When they cannot (a payload too heavy or too light for this total mass), the fuel is
    clipped to that range and the point mass carries the difference, moved so that the mass
    moment is the same: same mass and centre of gravity, hence the same steady flight. Such
    points are never flown; they let the table interpolate in mass at a fixed payload up to the
    edges of the loadings that exist. Locations in m (structural frame), masses in kg."""
    if not 0.0 <= payload_kg <= MAX_PAYLOAD_KG:
        raise ValueError(f"payload {payload_kg} kg outside 0..{MAX_PAYLOAD_KG:g} kg")
    fuel = mass_kg - EMPTY_MASS_KG - payload_kg
    tank_fuel = min(max(fuel, MIN_FUEL_KG), fuel_capacity_kg)
    if tank_fuel == fuel:
        return Loading(fuel_kg=fuel, payload_kg=payload_kg)
    carried = mass_kg - EMPTY_MASS_KG - tank_fuel
    if carried <= 0.0:
        raise ValueError(f"mass {mass_kg} kg is below empty mass + minimum fuel")
    moved = fuel - tank_fuel  # fuel mass the point mass stands in for (negative: taken away)
    location = tuple((payload_kg * p + moved * f) / carried
                     for p, f in zip(payload_location_m, fuel_location_m, strict=True))
    return Loading(fuel_kg=tank_fuel, payload_kg=carried, payload_location_m=location)
