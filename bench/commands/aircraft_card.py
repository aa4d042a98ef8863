"""`bench aircraft [--json]`: the aircraft's performance card from the model and its table."""

from __future__ import annotations

import argparse

from bench.commands.options import dumps_json
from bench.exit_codes import ExitCode

NAME = "aircraft"
HELP = "print the aircraft's performance card (stall, speeds, endurance, range, ceiling)"

_ROWS = (
    ("mass_kg", "mass (MTOW)", "kg"),
    ("stall_kt", "stall speed, sea level", "kt"),
    ("vmin_kt", "minimum speed (1.2 Vs), sea level", "kt"),
    ("vmax_sl_kt", "max level speed, sea level", "kt"),
    ("vmax_3000m_kt", "max level speed, 3,000 m", "kt TAS"),
    ("v_endurance_kt", "best-endurance speed, 3,000 m", "kt TAS"),
    ("fuel_flow_endurance_kg_h", "fuel flow at best endurance", "kg/h"),
    ("v_range_kt", "best-range speed, 3,000 m", "kt TAS"),
    ("fuel_flow_range_kg_h", "fuel flow at best range", "kg/h"),
    ("endurance_h", "endurance, full fuel, best-endurance speed", "h"),
    ("range_km", "still-air range, full fuel, best-range speed", "km"),
    ("ceiling_m", "service ceiling (0.5 m/s)", "m"),
    ("climb_rate_sl_mps", "best climb rate, sea level, take-off power", "m/s"),
    ("v_climb_sl_kt", "best-climb speed, sea level", "kt"),
    ("climb_rate_sl_mct_mps", "best climb rate, sea level, max continuous", "m/s"),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("--model", default="male", help="aircraft model folder (default male)")
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    """Compute and print the card."""
    from aircraft.card import compute_card
    from aircraft.performance import PerformanceTable
    from aircraft.sim import Aircraft

    card = compute_card(Aircraft(args.model), PerformanceTable(model=args.model)).as_dict()
    if args.json:
        print(dumps_json(card))
    else:
        width = max(len(label) for _, label, _ in _ROWS)
        for key, label, unit in _ROWS:
            print(f"{label:<{width}}  {card[key]:>9.1f} {unit}")
    return ExitCode.OK
