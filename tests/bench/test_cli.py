"""The `bench` entry point: sub-commands listed, usage errors exit 2."""

import subprocess
import sys


def run(*argv):
    return subprocess.run([sys.executable, "-m", "bench", *argv], capture_output=True,
                          text=True)


def test_help_lists_sub_commands():
    out = run("--help")
    assert out.returncode == 0
    assert "aircraft" in out.stdout and "calibrate" in out.stdout


def test_unknown_sub_command_is_usage_error():
    out = run("fly-me-to-the-moon")
    assert out.returncode == 2
    assert "Traceback" not in out.stderr


def test_console_script_matches_module():
    from bench.cli import main

    assert main(["--help"]) == 0
