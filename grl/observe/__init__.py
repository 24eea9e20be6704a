"""What any host publishes live (Foxglove WebSocket) and records (MCAP), and replay.

    from grl.observe import Observer, watch_simulation, read_recording

`Observer(rt, record=PATH, serve=(HOST, PORT), watch=NAMES)` opens the sinks; the host
calls `publish()` after each cycle and `close()` at the end. foxglove-sdk and mcap
(the `observe` extra) are imported only when a sink or a replay is asked for.
"""

from grl.observe.layout import layout_text
from grl.observe.observer import Observer
from grl.observe.replay import Recording, read_recording
from grl.observe.scene import watch_simulation
from grl.observe.sinks import DEFAULT_PORT, parse_address

__all__ = [
    "DEFAULT_PORT",
    "Observer",
    "Recording",
    "layout_text",
    "parse_address",
    "read_recording",
    "watch_simulation",
]
