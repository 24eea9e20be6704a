"""Shared by the tests of grl/testing: the examples folder, the plugin's pytest arguments."""

from __future__ import annotations

from importlib.metadata import entry_points
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

WALL = EXAMPLES / "wall-follow.grl"
"""The program the runner's tests test; TESTS: a pass and a failure of it."""
TESTS = f"""
(load "{WALL}")

(define-test "turns away when something appears ahead"
  (inputs (sonar (make-vector 16 3000.0)))
  (at 1.0 (set-input! sonar 0 250.0))
  (seconds 3)
  (expect (after 1.0 (within 0.2 (> (rt-vector-rotation base) 0.3)))))

(define-test "keeps its speed"
  (inputs (sonar (make-vector 16 3000.0)))
  (at 1.0 (set-input! sonar 0 250.0))
  (seconds 3)
  (expect (never (> front 3000)))
  (expect (always (> (rt-vector-translation base) 200))))
"""


def plugin_args() -> list[str]:
    """`-p grl.testing.plugin` unless the installed package's pytest11 entry point
    already loads it (loading it twice is an error)."""
    installed = any(e.value == "grl.testing.plugin" for e in entry_points(group="pytest11"))
    return [] if installed else ["-p", "grl.testing.plugin"]
