"""The Foxglove layout shipped with grl (layout.json): the 3D panel (world, path, pose,
sonar), a Plot of the watched signals, the plans table and the log.

`grl foxglove-layout [--watch NAMES] > grl.json` prints it; Foxglove imports it from
the Layouts menu. The file was made with foxglove-sdk's `foxglove.layouts`; reading it
needs nothing but json.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

LAYOUT = Path(__file__).resolve().parent / "layout.json"


def layout_text(watch: Iterable[str] = ()) -> str:
    """The layout as JSON text, with a Plot series for each watched signal."""
    layout = json.loads(LAYOUT.read_text(encoding="utf-8"))
    plot = _panel(layout["content"], "Plot")
    for name in watch:
        plot["config"]["paths"].append({"label": name, "value": f"/grl/signals/{name}.value"})
    return json.dumps(layout, indent=1)


def _panel(node: dict, kind: str) -> dict:
    if node.get("panelType") == kind:
        return node
    for item in node.get("items", ()):
        found = _panel(item["content"], kind)
        if found:
            return found
    return {}
