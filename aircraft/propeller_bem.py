"""Blade-element-momentum tables for the MALE's two-blade variable-pitch pusher propeller.

Writes `aircraft/male/Engines/prop_male_2b.xml` (JSBSim C_THRUST and C_POWER tables against
advance ratio J and blade angle at 75 % radius) from the blade geometry below, so the
propeller data is regenerated from physics rather than typed in:
`python -m aircraft.propeller_bem`.

Method: classical blade-element momentum theory with Prandtl tip loss (Glauert; see e.g.
McCormick, *Aerodynamics, Aeronautics and Flight Mechanics*, ch. 6), thin-aerofoil lift
slope with a stall cap, parabolic section drag.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class BladeGeometry:
    """Propeller geometry; chord is a fraction of the diameter, radius stations in r/R."""

    diameter_m: float = 1.75
    blades: int = 2
    hub_ratio: float = 0.2
    chord_root_over_d: float = 0.100  # at r/R = hub_ratio
    chord_tip_over_d: float = 0.050  # at r/R = 1
    cl_alpha_per_rad: float = 5.8
    alpha_zero_lift_rad: float = math.radians(-2.0)
    cl_max: float = 1.40  # rotating-blade stall delay raises it above the 2-D value
    cd_min: float = 0.009
    cd_k: float = 0.012
    cl_min_drag: float = 0.35
    installation_thrust_factor: float = 0.93  # pusher working in the fuselage wake


def _section(geom: BladeGeometry, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Section lift and drag coefficients with a soft stall beyond cl_max."""
    cl_lin = geom.cl_alpha_per_rad * (alpha - geom.alpha_zero_lift_rad)
    cl = np.clip(cl_lin, -0.8, geom.cl_max)
    excess = np.abs(cl_lin - cl)  # how far past stall, in lift units
    cd = geom.cd_min + geom.cd_k * (cl - geom.cl_min_drag) ** 2 + 0.15 * excess
    return cl, cd


def coefficients(
    geom: BladeGeometry, advance_ratio: float, beta75_rad: float, *, stations: int = 40
) -> tuple[float, float]:
    """Thrust and power coefficients C_T = T/(rho n^2 D^4), C_P = P/(rho n^3 D^5)."""
    x = np.linspace(geom.hub_ratio, 0.995, stations)
    chord = np.interp(x, [geom.hub_ratio, 1.0], [geom.chord_root_over_d, geom.chord_tip_over_d])
    # Constant geometric pitch: tan(beta) * x is the same at every station.
    beta = np.arctan(math.tan(beta75_rad) * 0.75 / x)
    j = max(advance_ratio, 1e-3)
    # Non-dimensional: n = 1 rev/s, D = 1, so V = J and the blade speed at r is pi x.
    v_axial = j
    v_tan = math.pi * x
    sigma = geom.blades * chord / (math.pi * x)  # local solidity B c / (2 pi r), r = x/2
    a = np.zeros_like(x)
    a_t = np.zeros_like(x)
    for _ in range(200):
        phi = np.arctan2(v_axial * (1 + a), v_tan * (1 - a_t))
        cl, cd = _section(geom, beta - phi)
        cn = cl * np.cos(phi) - cd * np.sin(phi)
        ct = cl * np.sin(phi) + cd * np.cos(phi)
        f_exp = np.exp(-geom.blades / 2 * (1 - x) / np.maximum(x * np.sin(phi), 1e-6))
        tip_loss = np.maximum(2 / math.pi * np.arccos(np.clip(f_exp, 0.0, 1.0)), 1e-3)
        s2 = np.maximum(np.sin(phi) ** 2, 1e-6)
        a_new = sigma * cn / (4 * tip_loss * s2 - sigma * cn)
        a_new = np.clip(a_new, -0.3, 0.6)
        at_new = sigma * ct / (4 * tip_loss * np.sin(phi) * np.cos(phi) + sigma * ct)
        at_new = np.clip(at_new, -0.3, 0.3)
        if np.max(np.abs(a_new - a)) + np.max(np.abs(at_new - a_t)) < 1e-9:
            break
        a = 0.5 * a + 0.5 * a_new
        a_t = 0.5 * a_t + 0.5 * at_new
    w2 = (v_axial * (1 + a)) ** 2 + (v_tan * (1 - a_t)) ** 2
    r = x / 2
    dr = np.gradient(r)
    thrust = geom.installation_thrust_factor * np.sum(0.5 * w2 * geom.blades * chord * cn * dr)
    torque = np.sum(0.5 * w2 * geom.blades * chord * ct * r * dr)
    return float(thrust), float(2 * math.pi * torque)


def tables(
    geom: BladeGeometry, advance: np.ndarray, pitch_deg: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """C_T and C_P on the grid (rows: advance ratio, columns: blade angle in degrees)."""
    ct = np.empty((advance.size, pitch_deg.size))
    cp = np.empty_like(ct)
    for i, j in enumerate(advance):
        for k, p in enumerate(pitch_deg):
            ct[i, k], cp[i, k] = coefficients(geom, float(j), math.radians(float(p)))
    return ct, cp


def _table_xml(name: str, advance: np.ndarray, pitch_deg: np.ndarray, data: np.ndarray) -> str:
    head = "            " + "".join(f"{p:10.1f}" for p in pitch_deg)
    rows = [
        f"      {j:6.2f}" + "".join(f"{v:10.5f}" for v in row)
        for j, row in zip(advance, data, strict=True)
    ]
    body = "\n".join([head, *rows])
    return (
        f'  <table name="{name}" type="internal">\n    <tableData>\n{body}\n'
        "    </tableData>\n  </table>\n"
    )


def write_propeller_xml(path: Path, geom: BladeGeometry | None = None) -> None:
    """Write the JSBSim propeller file for `geom` (default geometry) to `path`."""
    geom = geom or BladeGeometry()
    advance = np.round(np.arange(0.0, 2.01, 0.1), 2)
    pitch_deg = np.arange(10.0, 50.1, 5.0)
    ct, cp = tables(geom, advance, pitch_deg)
    diameter_in = geom.diameter_m / 0.0254
    xml = (
        '<?xml version="1.0"?>\n'
        "<!-- Generated by `python -m aircraft.propeller_bem`: do not edit by hand.\n"
        "     Two-blade variable-pitch pusher propeller of the MALE UAV; blade-element\n"
        f"     momentum theory, diameter {geom.diameter_m} m, constant geometric pitch. -->\n"
        '<propeller name="MALE 2-blade variable-pitch pusher (BEM)">\n'
        # 2.0 kg m2: blades and hub plus the engine reflected through the 2.43 gearbox; below
        # ~1.2 slug ft2 JSBSim's steady-state march (0.5 s steps) goes unstable at high power.
        "  <ixx unit=\"SLUG*FT2\"> 1.5 </ixx>\n"
        f'  <diameter unit="IN"> {diameter_in:.2f} </diameter>\n'
        f"  <numblades> {geom.blades} </numblades>\n"
        "  <gearratio> 2.43 </gearratio>\n"
        f"  <minpitch> {pitch_deg[0]:.1f} </minpitch>\n"
        f"  <maxpitch> {pitch_deg[-1]:.1f} </maxpitch>\n"
        "  <minrpm> 1646 </minrpm>\n"
        "  <maxrpm> 2263 </maxrpm>\n"
        + _table_xml("C_THRUST", advance, pitch_deg, ct)
        + _table_xml("C_POWER", advance, pitch_deg, cp)
        + "</propeller>\n"
    )
    path.write_text(xml)


if __name__ == "__main__":
    out = Path(__file__).parent / "male" / "Engines" / "prop_male_2b.xml"
    write_propeller_xml(out)
    print(f"wrote {out}")
