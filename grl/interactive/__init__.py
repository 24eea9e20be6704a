"""One interactive session for every front end: the REPL (repl/) and the Jupyter kernel
(grl/kernel) run the same `Session`, with the same meta-command table (`COMMANDS`).

- `Session`: a runtime, its control loop, the simulator or robot it drives, and what one
  input does (`handle`, `evaluate`); `cycle`, `run_cycles`, `report`, `display`.
- `Frontend`: what a front end renders (text lines, a result, an error, a rich display);
  the default writes text, the kernel sends Jupyter messages.
- `COMMANDS`, `Command`, `command`, `add`, `remove`: the meta-commands, one entry each
  (docs/architecture.md "Adding a meta-command").
- `ControlLoop`: the background thread that cycles at a fixed rate.
"""

from grl.interactive import control, timetravel, views  # noqa: F401  (they register commands)
from grl.interactive.commands import COMMANDS, Command, add, command, find, remove, run_command
from grl.interactive.frontend import Frontend
from grl.interactive.loop import ControlLoop
from grl.interactive.session import Quit, Session, complete

__all__ = [
    "COMMANDS",
    "Command",
    "ControlLoop",
    "Frontend",
    "Quit",
    "Session",
    "add",
    "command",
    "complete",
    "find",
    "remove",
    "run_command",
]
