"""The records of an MCAP file, read one at a time and checked, so that a recording cut
short (its writer died) is told from a damaged one, and each is located by byte.

`mcap` parses each record's body; the framing (opcode, length) and every CRC the file
carries (each chunk's, the data section's in DataEnd, the summary's in the Footer) are
checked here, so a flipped bit anywhere is found, not read as data. The rules are in
docs/observe.md (Broken recordings).
"""

from __future__ import annotations

import io
import os
import struct
import zlib
from collections.abc import Iterator
from typing import Any

from grl.errors import GrlError

MAGIC = b"\x89MCAP0\r\n"
FRAME = struct.Struct("<BQ")  # a record's opcode and the length of its body


class RecordFile:
    """The records of the MCAP file at `path`, in file order (a chunk's records in place
    of the chunk): `records()` yields them and raises the located GrlError of a damaged
    file; when the file ends before its footer, it stops and `cut` says where."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.cut: str | None = None  # why the file ends early, or None: it is whole

    def damaged(self, offset: int, why: str, where: str = "at") -> GrlError:
        return GrlError(f"{self.path}: damaged {where} byte {offset}: {why}")

    def records(self) -> Iterator[object]:
        try:
            f = open(self.path, "rb")
        except OSError as e:
            raise GrlError(f"cannot read {self.path}: {e.strerror}") from None
        with f:
            try:
                size = os.fstat(f.fileno()).st_size
                yield from self._records(f, size)
            except OSError as e:  # the disk, not the data
                raise GrlError(f"cannot read {self.path}: {e.strerror or e}") from None

    def _records(self, f, size: int) -> Iterator[object]:
        from mcap.opcode import Opcode
        from mcap.records import DataEnd, Footer

        magic = f.read(len(MAGIC))
        if magic != MAGIC[: len(magic)] or not magic:
            raise GrlError(f"{self.path}: not an MCAP file (it does not start as one does)")
        if len(magic) < len(MAGIC):
            self.cut = "it ends inside its first bytes"
            return
        crc = zlib.crc32(magic)  # of the data section, up to DataEnd
        summary: int | None = None  # the summary section's CRC, from its start
        summary_start = 0
        offset = len(MAGIC)
        while True:
            frame = f.read(FRAME.size)
            if not frame:
                self.cut = f"it ends at byte {offset} without its footer"
                return
            if len(frame) < FRAME.size or FRAME.unpack(frame)[1] > size - offset - FRAME.size:
                self.cut = f"its record at byte {offset} runs past its end at byte {size}"
                return
            opcode, length = FRAME.unpack(frame)
            body = f.read(length)
            try:
                kind = Opcode(opcode)
            except ValueError:
                raise self.damaged(offset, f"a record of no known kind (opcode {opcode})") from None
            if kind is Opcode.FOOTER:
                footer = self._parse(Footer.read, body, offset, kind)
                if summary is not None and footer.summary_crc:
                    summary = zlib.crc32(frame + body[:16], summary)
                    start = footer.summary_start
                    if start and start != summary_start or footer.summary_crc != summary:
                        raise self.damaged(
                            offset, "its summary section does not match its CRC", "before"
                        )
                end = f.read(len(MAGIC))
                if end != MAGIC[: len(end)]:
                    raise self.damaged(offset + FRAME.size + length, "its closing bytes")
                if len(end) < len(MAGIC):
                    self.cut = "it ends inside its closing bytes"
                return
            if summary is not None:  # the summary's records: only framed (the CRC checks them)
                summary = zlib.crc32(body, zlib.crc32(frame, summary))
            elif kind is Opcode.DATA_END:
                end = self._parse(DataEnd.read, body, offset, kind)
                if end.data_section_crc and end.data_section_crc != crc:
                    raise self.damaged(offset, "its data section does not match its CRC", "before")
                summary, summary_start = 0, offset + FRAME.size + length
            else:
                crc = zlib.crc32(body, zlib.crc32(frame, crc))
                yield from self._data(kind, body, offset)
            offset += FRAME.size + length

    def _data(self, kind, body: bytes, offset: int) -> Iterator[object]:
        """A record of the data section: itself, or a chunk's records (its CRC checked)."""
        from mcap.opcode import Opcode
        from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema
        from mcap.stream_reader import breakup_chunk

        readers = {
            Opcode.HEADER: Header.read,
            Opcode.METADATA: Metadata.read,
            Opcode.SCHEMA: Schema.read,
            Opcode.CHANNEL: Channel.read,
            Opcode.MESSAGE: lambda s: Message.read(s, len(body)),
        }
        if kind is Opcode.CHUNK:
            chunk = self._parse(Chunk.read, body, offset, kind)
            try:
                inner = breakup_chunk(chunk, validate_crc=True)
            except Exception as e:  # mcap, lz4 or zstd on damaged bytes
                raise self.damaged(offset, f"its chunk cannot be read ({_why(e)})") from None
            yield from inner
        elif kind in readers:
            yield self._parse(readers[kind], body, offset, kind)
        # the rest (message indexes, attachments) say nothing a replay needs

    def _parse(self, read, body: bytes, offset: int, kind) -> Any:
        stream = _Exact(io.BytesIO(body))
        try:
            record = read(stream)
        except Exception as e:  # mcap's parser on damaged bytes
            raise self.damaged(offset, f"its {kind.name.lower()} record ({_why(e)})") from None
        return record


def _why(e: Exception) -> str:
    text = str(e).strip()
    return f"{type(e).__name__}: {text}" if text else type(e).__name__


class _Exact:
    """mcap's ReadDataStream, strict: reading past the record's body is an error (mcap's
    own returns what there is, so a damaged length would read as a shorter string)."""

    def __init__(self, stream: io.BytesIO) -> None:
        from mcap.data_stream import ReadDataStream

        self._inner = ReadDataStream(stream)

    def __getattr__(self, name: str):
        return getattr(self._inner, name)

    def read(self, length: int) -> bytes:
        data = self._inner.read(length)
        if len(data) < length:
            raise EOFError("the record ends inside a field")
        return data

    def read1(self) -> int:
        return self.read(1)[0]

    def read2(self) -> int:
        return struct.unpack("<H", self.read(2))[0]

    def read4(self) -> int:
        return struct.unpack("<I", self.read(4))[0]

    def read8(self) -> int:
        return struct.unpack("<Q", self.read(8))[0]

    def read_prefixed_string(self) -> str:
        return str(self.read(self.read4()), "utf-8")

    @property
    def count(self) -> int:
        return self._inner.count
