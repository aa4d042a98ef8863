"""The `bench` entry point: the sub-commands the README documents are the ones listed, usage
errors exit 2 with argparse's message, and the console script is `python -m bench`."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from bench.cli import main

ROOT = Path(__file__).resolve().parents[2]
# the reference: the README's one section per sub-command, "### `bench NAME ...`"
DOCUMENTED = sorted(set(re.findall(r"^### `bench (\w+)", (ROOT / "README.md").read_text(),
                                   flags=re.MULTILINE)))


# argparse wraps help to the terminal's width: the same width in and out of process
ENV = {**os.environ, "COLUMNS": "80"}


def run(*argv):
    return subprocess.run([sys.executable, "-m", "bench", *argv], capture_output=True,
                          text=True, env=ENV)


def _listed(help_text: str) -> list[str]:
    # argparse lists sub-commands indented by four spaces under "positional arguments"
    block = help_text.split("positional arguments:", 1)[1].split("options:", 1)[0]
    return sorted(m.group(1) for m in re.finditer(r"^    (\w+)", block, flags=re.MULTILINE))


def test_help_lists_the_documented_sub_commands():
    assert len(DOCUMENTED) >= 7, DOCUMENTED
    out = run("--help")
    assert out.returncode == 0
    assert out.stdout.startswith("usage: bench ")
    assert _listed(out.stdout) == DOCUMENTED


def test_unknown_sub_command_is_usage_error():
    out = run("fly-me-to-the-moon")
    assert out.returncode == 2 and out.stdout == ""
    assert "Traceback" not in out.stderr
    last = out.stderr.strip().splitlines()[-1]
    assert last.startswith("bench: error: argument COMMAND: invalid choice: 'fly-me-to-the-moon'")
    assert sorted(re.findall(r"'(\w+)'", last.split("choose from", 1)[1])) == DOCUMENTED


def test_console_script_matches_module(capsys, monkeypatch):
    script = shutil.which("bench", path=str(Path(sys.executable).parent))
    assert script is not None, "the `bench` console script is not installed beside python"
    by_script = subprocess.run([script, "--help"], capture_output=True, text=True, env=ENV)
    by_module = run("--help")
    assert by_script.returncode == by_module.returncode == 0
    assert by_script.stdout == by_module.stdout
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["--help"]) == 0
    assert capsys.readouterr().out == by_module.stdout
