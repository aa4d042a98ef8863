"""The test bench: scenarios, simulation loop, supervision, logging, checks, CLI."""
