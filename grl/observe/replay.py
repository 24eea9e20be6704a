"""Replaying an MCAP recording: the inputs of each recorded cycle, fed to a program.

`grl run FILE --inputs REC.mcap` sets every recorded input before each cycle, with
the recording's `dt`, so the program computes what it computed on the robot, cycle
for cycle. The file is read with `mcap` (the reference reader), imported only here.
"""

from __future__ import annotations

import json
import math
import os

from grl.errors import GrlError, InputError

from .program import digest, program_files
from .records import RecordFile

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
        self.texts: dict[str, str] = {}  # the record grl.source: each file's text, by path
        self.first = 0  # the first recorded cycle's number (a session recorded from later on)
        self.notes: list[str] = []  # one line each, for standard error: cut short, ...

    @property
    def dt(self) -> float | None:
        try:
            return float(self.metadata["dt"])
        except (KeyError, ValueError):
            return None

    @property
    def source(self) -> list[tuple[str, str]]:
        """(path, text) of each file of the program that made the recording, in load
        order (empty for a recording made before grl kept them)."""
        try:
            files = json.loads(self.metadata.get("files", "[]"))
        except ValueError:
            return []
        return [(p, self.texts[p]) for p in files if isinstance(p, str) and p in self.texts]

    def check(self, rt, program: str, any_program: bool = False) -> None:
        """Refuse a program whose inputs are not the recording's (names, then types),
        then one other than the program that made it (unless `any_program`: then a
        warning), which --any-program can only replay if its inputs fit."""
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
        self.check_program(program, any_program)

    def check_program(self, program: str, any_program: bool = False) -> None:
        """The digest of `program`'s files against the recording's (docs/observe.md)."""
        recorded = self.metadata.get("digest")
        if recorded is None:
            why = (
                "it was recorded before recordings held their program's digest"
                if "sha256" in self.metadata
                else "its host ran no program file"
            )
            self.notes.append(
                f"note: {self.path} does not say which program made it ({why}): not checked"
            )
            return
        try:
            files = program_files(program)
        except (OSError, GrlError):
            return  # loading it said what is wrong
        if digest(files) == recorded:
            return
        made = self.metadata.get("program", "another program")
        changed = [p for p, text in files if p in self.texts and self.texts[p] != text]
        if os.path.basename(made) == os.path.basename(program):
            why = f"{self.path} was recorded by another version of {program}" + (
                f" ({', '.join(changed)} changed since)" if changed else ""
            )
        else:
            why = f"{self.path} was recorded by {made}, not by {program}"
        if not any_program:
            raise GrlError(f"{why}; --any-program replays it anyway")
        self.notes.append(f"warning: {why}; replaying it anyway (--any-program)")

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
    """Read the grl metadata and the input channels of an MCAP file: a damaged file is a
    located GrlError; one cut short gives the complete cycles it holds, and says so."""
    try:
        import mcap  # noqa: F401
    except ImportError:
        raise GrlError(
            "replaying an MCAP recording needs mcap: pip install 'grl[observe]'"
        ) from None
    from mcap.records import Channel, Message, Metadata

    file = RecordFile(path)
    metadata: dict[str, dict[str, str]] = {}
    topics: dict[int, str] = {}  # channel id: input name
    by_cycle: dict[int, dict[str, object]] = {}
    for record in file.records():
        if isinstance(record, Metadata):
            metadata[record.name] = dict(record.metadata)
        elif isinstance(record, Channel):
            if record.topic.startswith(INPUTS):
                topics[record.id] = record.topic[len(INPUTS) :]
        elif isinstance(record, Message) and record.channel_id in topics:
            name = topics[record.channel_id]
            cycle, value = _input_message(path, name, record.data)
            by_cycle.setdefault(cycle, {})[name] = value
    meta = metadata.get("grl")
    if meta is None:
        if file.cut is not None:
            raise GrlError(f"{path}: cut short before its grl metadata ({file.cut})")
        raise GrlError(f"{path}: not a grl recording (no grl metadata)")
    names = _metadata_list(path, meta, "inputs")
    _metadata_dt(path, meta)
    cycles = [by_cycle[k] for k in sorted(by_cycle)]
    cut = file.cut
    if cut is None and "grl.end" not in metadata:
        cut = "it has no grl.end record: its host stopped without finishing it"
    if cut is not None:  # the cycles after the last complete one were being written
        while cycles and any(n not in cycles[-1] for n in names):
            cycles.pop()
        if not cycles:
            raise GrlError(f"{path}: cut short before its first complete cycle ({cut})")
    for k, c in enumerate(cycles):
        missing = [n for n in names if n not in c]
        if missing:
            raise GrlError(f"{path}: cycle {k} has no value for {', '.join(missing)}")
    recording = Recording(path, meta, names, cycles)
    recording.first = min(by_cycle) if by_cycle else 0
    recording.texts = metadata.get("grl.source", {})
    if cut is not None:
        recording.notes.append(
            f"note: {path} was cut short ({cut}): replaying the {len(cycles)} complete "
            f"cycle{'' if len(cycles) == 1 else 's'} it holds"
        )
    return recording


def _input_message(path: str, name: str, data: bytes) -> tuple[int, object]:
    """(cycle, value) of a message on /grl/inputs/NAME."""
    try:
        body = json.loads(data)
        cycle, value = body["cycle"], body["value"]
    except (ValueError, TypeError, KeyError):
        raise GrlError(
            f"{path}: damaged: a message on {INPUTS}{name} is not a grl value message"
        ) from None
    if type(cycle) is not int or cycle < 0:
        raise GrlError(f"{path}: damaged: a message on {INPUTS}{name} has no cycle number")
    return cycle, value


def _metadata_list(path: str, meta: dict[str, str], key: str) -> list[str]:
    try:
        names = json.loads(meta.get(key, "[]"))
    except ValueError:
        names = None
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise GrlError(f"{path}: damaged: its grl metadata's {key} is not a list of names")
    return names


def _metadata_dt(path: str, meta: dict[str, str]) -> None:
    try:
        dt = float(meta["dt"])
    except (KeyError, ValueError):
        dt = math.nan
    if not (math.isfinite(dt) and dt > 0):
        raise GrlError(f"{path}: damaged: its grl metadata's dt is not a positive number")
