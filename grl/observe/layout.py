"""The Foxglove layout shipped with grl (layout.json): the 3D panel (world, path, pose,
sonar), a Plot of the watched signals, the plans table, two State Transitions panels
(each plan's and action's state over time; each arbitration's winner) and the log.

`grl foxglove-layout [--watch NAMES] [--program P.grl] > grl.json` prints it, with a
series for each plan, action and arbitration of P.grl; Foxglove imports it from the
Layouts menu. The file was made with foxglove-sdk's `foxglove.layouts`; reading it needs
nothing but json.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

LAYOUT = Path(__file__).resolve().parent / "layout.json"


def layout_text(
    watch: Iterable[str] = (), callees: Iterable[str] = (), arbitrations: Iterable[str] = ()
) -> str:
    """The layout as JSON text, with a Plot series for each watched signal and a State
    Transitions series for each action or plan (`callees`) and arbitration."""
    layout = json.loads(LAYOUT.read_text(encoding="utf-8"))
    plot = _panel(layout["content"], "Plot")
    for name in watch:
        plot["config"]["paths"].append({"label": name, "value": f"/grl/signals/{name}.value"})
    plans, winners = _panels(layout["content"], "StateTransitions")
    for name in callees:
        plans["config"]["paths"].append({"label": name, "value": f"/grl/plans/{name}.state"})
    for name in arbitrations:
        winners["config"]["paths"].append(
            {"label": name, "value": f"/grl/arbitration/{name}.winner"}
        )
    return json.dumps(layout, indent=1)


def _panels(node: dict, kind: str) -> list[dict]:
    """Every panel of this kind, in layout order."""
    if node.get("panelType") == kind:
        return [node]
    return [p for item in node.get("items", ()) for p in _panels(item["content"], kind)]


def _panel(node: dict, kind: str) -> dict:
    found = _panels(node, kind)
    return found[0] if found else {}
