"""Sub-commands of `bench`; each module has NAME, HELP, add_arguments(parser), run(args)."""

from bench.commands import aircraft_card, algorithms, batch, calibrate, plan, report, run

COMMANDS = (aircraft_card, calibrate, plan, algorithms, run, batch, report)
