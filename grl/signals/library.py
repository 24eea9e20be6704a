"""The libraries of forms a Runtime installs after the signal forms.

The runtime stands below the packages that define the language's higher forms (the
behavior library, actions and plans), so it cannot import them: each registers its
installer here when it is imported, and the package face `grl` imports them before
it hands out `Runtime`. Libraries install in the order they registered (the plans
package imports the behavior library first, so that order does not depend on which
one a program happened to import first).
"""

from __future__ import annotations

from collections.abc import Callable

from grl.scheme import Interpreter
from grl.signals.table import SignalTable

Installer = Callable[[Interpreter, SignalTable], None]

_libraries: dict[str, Installer] = {}


def add_library(name: str, install: Installer) -> None:
    """Register `install(interp, table)`, called for every new Runtime."""
    _libraries.setdefault(name, install)


def install_libraries(interp: Interpreter, table: SignalTable) -> None:
    for install in _libraries.values():
        install(interp, table)
