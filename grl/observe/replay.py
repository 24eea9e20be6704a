"""Replaying an MCAP recording: the inputs of each recorded cycle, fed to a program.

`grl run FILE --inputs REC.mcap` sets every recorded input before each cycle, with
the recording's `dt`, so the program computes what it computed on the robot, cycle
for cycle. The file is read with `mcap` (the reference reader), imported only here.
"""

from __future__ import annotations

import json

from grl.errors import GrlError, InputError

INPUTS = "/grl/inputs/"


class Recording:
    """What a recorded run's program was given: per cycle, each input's value."""

    def __init__(
        self, path: str, metadata: dict[str, str], names: list[str], cycles: list[dict[str, object]]
    ) -> None:
        self.path = path
        self.metadata = metadata
        self.names = names
        self.cycles = cycles

    @property
    def dt(self) -> float | None:
        try:
            return float(self.metadata["dt"])
        except (KeyError, ValueError):
            return None

    def check(self, rt, program: str) -> None:
        """Refuse a program whose inputs are not the recording's (names, then types)."""
        have = [d.name for d in rt.definitions() if d.role == "input"]
        for n in self.names:
            if n not in have:
                raise GrlError(
                    f"{self.path} records the input {n}, which {program} does not "
                    f"define (its inputs: {', '.join(have) or 'none'})"
                )
        for n in have:
            if n not in self.names:
                raise GrlError(
                    f"{program} has the input {n}, which {self.path} does not "
                    f"record (it records: {', '.join(self.names) or 'none'})"
                )
        if self.cycles:
            self.feed(rt, 0)

    def feed(self, rt, k: int) -> None:
        """Set the inputs of recorded cycle `k`."""
        for name, value in self.cycles[k].items():
            try:
                rt.set_input(name, value)
            except InputError as e:
                raise GrlError(
                    f"{self.path} does not fit the program: cycle {k}: "
                    f"{e.sentence() if hasattr(e, 'sentence') else e}"
                ) from None


def read_recording(path: str) -> Recording:
    """Read the grl metadata and the input channels of an MCAP file."""
    try:
        from mcap.exceptions import McapError
        from mcap.reader import make_reader
    except ImportError:
        raise GrlError(
            "replaying an MCAP recording needs mcap: pip install 'grl[observe]'"
        ) from None
    try:
        f = open(path, "rb")  # noqa: SIM115
    except OSError as e:
        raise GrlError(f"cannot read {path}: {e.strerror}") from None
    with f:
        try:
            reader = make_reader(f)
            metadata: dict[str, str] = {}
            for m in reader.iter_metadata():
                if m.name == "grl":
                    metadata = dict(m.metadata)
            if not metadata:
                raise GrlError(f"{path}: not a grl recording (no grl metadata)")
            by_cycle: dict[int, dict[str, object]] = {}
            for _, channel, message in reader.iter_messages(log_time_order=True):
                if channel.topic.startswith(INPUTS):
                    body = json.loads(message.data)
                    by_cycle.setdefault(body["cycle"], {})[channel.topic[len(INPUTS) :]] = body[
                        "value"
                    ]
        except (McapError, ValueError, KeyError, EOFError) as e:
            raise GrlError(f"{path}: not a readable MCAP recording ({e})") from None
    try:
        names = json.loads(metadata.get("inputs", "[]"))
    except ValueError:
        names = []
    cycles = [by_cycle[k] for k in sorted(by_cycle)]
    for k, c in enumerate(cycles):
        missing = [n for n in names if n not in c]
        if missing:
            raise GrlError(f"{path}: cycle {k} has no value for {', '.join(missing)}")
    return Recording(path, metadata, names, cycles)
