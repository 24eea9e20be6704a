"""`grl replay X.mcap`: a recording run again, through the program that made it (the
recording holds its source) or another, with a history of every cycle to look back at.

- `--diff`: each cycle's outputs against the recorded ones (exit 0: identical in every
  cycle; 1: they differ, the first differing cycle and each output's count and largest
  difference told);
- `--plot OUT.png`: both runs' outputs over time;
- `--at C` with `--why NAME` or `--value EXPR`: what `,why` and `,at` say, at a recorded
  cycle.

Open-loop, like any replay: the recorded inputs are fed whatever the program commands.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile

from grl.errors import GrlError

from .options import add_questions, answer_questions, check_questions
from .records import RecordFile
from .replay import Recording, read_recording
from .values import to_json

OUTPUTS = "/grl/outputs/"


def add_command(sub: argparse._SubParsersAction) -> None:
    r = sub.add_parser(
        "replay",
        help="run an MCAP recording again: compare, plot, or ask why at a cycle",
    )
    r.add_argument("recording", metavar="X.mcap")
    r.add_argument(
        "--program",
        default="",
        metavar="P.grl",
        help="replay through P.grl (default: the program the recording holds)",
    )
    r.add_argument(
        "--diff",
        action="store_true",
        help="compare the outputs with the recorded ones (exit 1 if they differ)",
    )
    r.add_argument("--plot", default="", metavar="OUT.png", help="draw both runs' outputs")
    add_questions(r)  # --at C --why NAME / --value EXPR
    r.set_defaults(run=replay_command)


def replay_command(args: argparse.Namespace) -> int:
    check_questions(args)
    recording = read_recording(args.recording)
    with tempfile.TemporaryDirectory(prefix="grl-replay-") as folder:
        program = args.program or recorded_program(recording, folder)
        rt, replayed = run_again(recording, program, any_program=bool(args.program))
    for note in recording.notes:
        print(note, file=sys.stderr)
    outputs = [d.name for d in rt.definitions() if d.role == "output"]
    status = 0
    if args.diff:
        recorded = recorded_outputs(args.recording, outputs, len(recording.cycles), recording.first)
        lines, same = compare(outputs, recorded, replayed, recording.first)
        print("\n".join(lines))
        status = 0 if same else 1
        if args.plot:
            plot(args.plot, rt.dt, outputs, recorded, replayed)
    elif args.plot:
        recorded = recorded_outputs(args.recording, outputs, len(recording.cycles), recording.first)
        plot(args.plot, rt.dt, outputs, recorded, replayed)
    answer_questions(args, rt.history, sys.stdout)
    if not (args.diff or args.plot or args.at is not None):
        print(f"replayed {len(recording.cycles)} cycles of {args.recording} through {program}")
    return status


def recorded_program(recording: Recording, folder: str) -> str:
    """The recorded program's files written under `folder` as they were laid out (an
    include finds its file where it did): the path of the main one."""
    files = recording.source
    if not files:
        raise GrlError(
            f"{recording.path} holds no program (its host ran no program file, or it was "
            "recorded before recordings kept their source): give one with --program P.grl"
        )
    paths = [os.path.abspath(p) for p, _ in files]
    root = os.path.commonpath([os.path.dirname(p) for p in paths])
    for path, (_, text) in zip(paths, files):
        target = os.path.join(folder, os.path.relpath(path, root))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)
    main = recording.metadata.get("program", files[0][0])
    return os.path.join(folder, os.path.relpath(os.path.abspath(main), root))


def run_again(recording: Recording, program: str, any_program: bool):  # -> (Runtime, values)
    """The program run on every recorded cycle's inputs, its history holding them all:
    (the runtime, each output's JSON value per cycle)."""
    from grl import Runtime

    dt = recording.dt or 0.05
    rt = Runtime(dt=dt)
    rt.load(program)
    recording.check(rt, program, any_program)  # another program: a warning, not a refusal
    if recording.first:  # a session recorded from a later cycle: its numbers, its times
        rt.cycle = recording.first
        recording.notes.append(
            f"note: {recording.path} starts at cycle {recording.first}: replayed from the "
            "program's first state, not the session's at that cycle (its outputs may differ "
            "for that reason)"
        )
    cycles = len(recording.cycles)
    rt.keep_history(max(cycles, 1) * dt + dt)
    outputs = [d.name for d in rt.definitions() if d.role == "output"]
    replayed: dict[str, list[object]] = {name: [] for name in outputs}
    for k in range(cycles):
        recording.feed(rt, k)
        rt.step()
        for name in outputs:
            replayed[name].append(json.loads(to_json(rt.value(name))))
    return rt, replayed


def recorded_outputs(
    path: str, names: list[str], cycles: int, first: int = 0
) -> dict[str, list[object]]:
    """Each output's recorded JSON value per cycle from `first` (None where the recording
    has none)."""
    from mcap.records import Channel, Message

    topics: dict[int, str] = {}
    out: dict[str, list[object]] = {name: [None] * cycles for name in names}
    for record in RecordFile(path).records():
        if isinstance(record, Channel) and record.topic.startswith(OUTPUTS):
            name = record.topic[len(OUTPUTS) :]
            if name in out:
                topics[record.id] = name
        elif isinstance(record, Message) and record.channel_id in topics:
            body = json.loads(record.data)
            cycle = body.get("cycle")
            if isinstance(cycle, int) and 0 <= cycle - first < cycles:
                out[topics[record.channel_id]][cycle - first] = body.get("value")
    return out


def compare(
    names: list[str],
    recorded: dict[str, list[object]],
    replayed: dict[str, list[object]],
    start: int = 0,
) -> tuple[list[str], bool]:
    """The --diff report, and whether every output is the same in every cycle."""
    first: int | None = None
    counts: dict[str, int] = {}
    largest: dict[str, float] = {}
    cycles = len(next(iter(replayed.values()), []))
    for name in names:
        for k, (was, now) in enumerate(zip(recorded[name], replayed[name])):
            d = difference(was, now)
            if d:
                counts[name] = counts.get(name, 0) + 1
                largest[name] = max(largest.get(name, 0.0), d)
                first = k if first is None else min(first, k)
    if first is None:
        return [f"identical: {cycles} cycles, every output ({', '.join(names)})"], True
    lines = [f"the outputs first differ at cycle {first + start}"]
    for name in names:
        if name in counts:
            lines.append(
                f"  {name}: differs in {counts[name]} of {cycles} cycles, "
                f"by at most {largest[name]:g}"
            )
    return lines, False


def difference(a: object, b: object) -> float:
    """How far apart two JSON values are: 0 the same; numbers by their distance, objects
    and arrays by their largest part's; anything else (a missing value) inf."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return math.inf
        return max((difference(a[k], b[k]) for k in a), default=0.0)
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return math.inf
        return max((difference(x, y) for x, y in zip(a, b)), default=0.0)
    if isinstance(a, bool) or isinstance(b, bool):
        return 0.0 if a is b else 1.0
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return 0.0 if a == b else abs(float(a) - float(b))
    return 0.0 if a == b else math.inf


def plot(
    path: str,
    dt: float,
    names: list[str],
    recorded: dict[str, list[object]],
    replayed: dict[str, list[object]],
) -> None:
    from grl.sim import runs

    times = [k * dt for k in range(len(next(iter(replayed.values()), [])))]
    fig = runs.two_runs(times, runs.series(names, recorded, replayed), ("recorded", "replayed"))
    try:
        fig.savefig(path, dpi=80)
    except OSError as e:
        raise GrlError(f"cannot write {path}: {e.strerror}") from None
    print(f"wrote {path}")
