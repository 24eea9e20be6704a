"""Shared by the tests of grl/testing: the examples folder, the plugin's pytest arguments."""

from __future__ import annotations

from importlib.metadata import entry_points
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def plugin_args() -> list[str]:
    """`-p grl.testing.plugin` unless the installed package's pytest11 entry point
    already loads it (loading it twice is an error)."""
    installed = any(e.value == "grl.testing.plugin" for e in entry_points(group="pytest11"))
    return [] if installed else ["-p", "grl.testing.plugin"]
