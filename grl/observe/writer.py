"""The recording's writer: a process of its own that encodes and writes the MCAP file.

    python -m grl.observe.writer      (started by FileSink; speaks on stdin/stdout)

The control loop only gathers each cycle's payloads and sends them here in batches
(pickled, length-prefixed, on standard input), so the cost of a recording to the
loop is the gathering, not the encoding (bench/observe.py). The first batch is
("start", path, metadata); each reply is one JSON line on standard output. The end of
standard input finishes the file, so it is complete even if the host dies.

Its end is the end of its input, never a signal: it runs in a process group of its own
(so a terminal's Ctrl-C does not reach it) and ignores SIGINT, SIGTERM and SIGHUP (which
a service manager or `kill -- -PGID` may still send it), so the host that was signalled
finishes the file with its last cycles and end metadata.
"""

from __future__ import annotations

import json
import os
import pickle
import signal
import struct
import sys
import time
from collections.abc import Callable
from typing import Any

from .encode import CHANNELS, CYCLE, adopt, encoder, make_channel, plans_after, plans_body
from .values import message_head, value_body

HEADER = struct.Struct("<I")
CHUNK = 64 * 1024  # uncompressed bytes a chunk of the file holds: some 3 s of wall-follow


def read_batches(stream):
    """Each pickled batch on `stream`, until its end."""
    while True:
        head = stream.read(HEADER.size)
        if len(head) < HEADER.size:
            return
        (n,) = HEADER.unpack(head)
        data = stream.read(n)
        if len(data) < n:  # the host died while sending it: the file ends before it
            return
        yield pickle.loads(data)


def raw_log(channel) -> Callable[[bytes, int, None], None]:
    """`log(message, log_time, None)` of a channel of bytes: the SDK's own, without the
    checks of Channel.log that a writer of every cycle's values pays for each message."""
    base = getattr(channel, "base", None)
    if base is not None and hasattr(base, "log"):
        return base.log
    return lambda message, log_time, sink: channel.log(message, log_time=log_time)


def typed_log(channel) -> Callable[[object, int, None], None]:
    """`log(message, log_time, None)` of a channel of foxglove message objects."""
    return lambda message, log_time, sink: channel.log(message, log_time=log_time)


def reply(**what: object) -> None:
    sys.stdout.write(json.dumps(what) + "\n")
    sys.stdout.flush()


def write_items(batches, writer, context) -> dict[str, str]:
    """Write every batch's items to the file; the end metadata the host sent, if any."""
    # id: (its log, its message maker, its spec, the channel)
    channels: dict[int, tuple[Callable, Callable, Any, Any]] = {}  # spec: the kind's own
    values: list[Callable] = []  # the channels of a cycle's record, in its order
    bodies: list[Callable] = []
    plans: Callable | None = None
    body = b""
    end: dict[str, str] = {}
    for batch in batches:
        for item in batch:
            head = item[0]
            if head == CYCLE:
                if len(item) == 6:
                    _, ns, cycle, t, vals, rows = item
                    shared = None
                else:  # with the messages a viewer got: written as they are
                    _, ns, cycle, t, vals, rows, shared = item
                start = message_head(cycle, t)  # the same for every value of the cycle
                if shared is None:
                    for log, json_of, v in zip(values, bodies, vals):
                        log(start + json_of(v) + b"}", ns, None)
                else:
                    for log, json_of, v, m in zip(values, bodies, vals, shared):
                        log(start + json_of(v) + b"}" if m is None else m, ns, None)
                if rows is not None:  # else the plans are as in the cycle before
                    body = plans_body(rows).encode()
                if plans is None:
                    raise ValueError("a cycle's record before the order of its values")
                m = shared[-1] if shared is not None else None
                plans(plans_after(start, body) if m is None else m, ns, None)
            elif type(head) is int:
                if head > 0:
                    log, make = channels[head][:2]
                    log(make(item[2]), item[1], None)
                else:  # a message a viewer got, made in the host
                    channels[-head][0](item[2], item[1], None)
            elif head == "values":
                values = [channels[i][0] for i in item[1]]
                bodies = [value_body(channels[i][2]) for i in item[1]]
                plans = channels[item[2]][0]
            elif head == "open":
                _, ident, kind, topic, spec = item
                if type(kind) is not str:  # the entry of a kind the host added (encode.opened)
                    kind = adopt(kind)
                channel = make_channel(kind, topic, spec, context)
                log = raw_log(channel) if CHANNELS[kind].bytes else typed_log(channel)
                channels[ident] = (log, encoder(kind, spec), spec, channel)
            elif head == "close":
                channels.pop(item[1])[3].close()
            elif head == "metadata":  # ("metadata", name, {key: text})
                writer.write_metadata(item[1], item[2])
            elif head == "end":
                end = item[1]
    return end


def batch_scheduling() -> None:
    """Where the system has it (Linux), run as a batch process: its fair share of the
    processor as before, but a batch of cycles arriving does not preempt the control
    loop that sent it when the two share a core; on a machine with a core free for
    the writer it changes nothing."""
    try:
        os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))
    except (AttributeError, OSError):
        pass


def main() -> int:
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, signal.SIG_IGN)
    batch_scheduling()
    batches = read_batches(sys.stdin.buffer)
    try:
        [(_, path, metadata)] = next(batches)
    except StopIteration:
        return 0
    try:
        import foxglove
        from foxglove.mcap import MCAPCompression, MCAPWriteOptions

        context = foxglove.Context()
        # lz4: cheaper than zstd, so the writer keeps up with a fast run; chunks of
        # CHUNK bytes, so a writer that dies (a power cut) loses at most the last one
        writer = foxglove.open_mcap(
            path,
            allow_overwrite=True,
            context=context,
            writer_options=MCAPWriteOptions(compression=MCAPCompression.Lz4, chunk_size=CHUNK),
        )
        writer.write_metadata("grl", metadata)
    except Exception as e:  # told to the host, which reports it
        reply(error=str(e))
        return 1
    reply(ok=True)
    cpu = time.process_time()  # what writing costs, from here (its start-up apart)
    try:
        end = write_items(batches, writer, context)
    except BaseException:
        writer.close()  # a bug of grl's: what the file holds is still readable, cut short
        raise
    if end:
        writer.write_metadata("grl.end", end)
    writer.close()
    reply(closed=True, cpu=time.process_time() - cpu)
    os._exit(0)  # the file is complete: skip the interpreter's and the SDK's teardown


if __name__ == "__main__":
    sys.exit(main())
