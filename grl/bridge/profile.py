"""Robot profiles: which GRL input or output travels on which ROS 2 topic, how.

A profile is a TOML file (docs/bridge.md has the format); `load_profile(name_or_path)`
takes a bundled profile's name (`turtlebot`) or a path. Everything a profile says is
checked against the message definitions here, before anything runs, and a mistake is
reported at its file:line. What it says about the program (that `sonar` is a vector
of 16 numbers) is checked when a Bridge binds it to a Runtime (grl/bridge/convert.py).
"""

from __future__ import annotations

import difflib
import re
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from grl.errors import GrlError
from grl.reader import Span, register_source

from . import messages
from .conversions import CONVERSIONS, FIELD_KINDS, Conversion
from .messages import Leaf
from .middleware import COMMAND_QOS, SENSOR_QOS, Qos
from .session import check_topic

PROFILES_DIR = Path(__file__).resolve().parent / "profiles"
DEFAULT_STALE_MS = 500.0

_TOP_KEYS = ("name", "stale_ms", "inputs", "outputs")
_INPUT_KEYS: tuple[str, ...] = ("topic", "type", "field", "convert", "scale", "offset", "min")
_INPUT_KEYS += ("max", "stale_ms", "qos")
_OUTPUT_KEYS = ("topic", "type", "field", "fields", "scale", "qos")
# ROS 2's QoS presets a topic's `qos` may name (ros2 topic pub --qos-profile); or a table of
# reliability, durability and depth, the rest the role's own (inputs sensor_data, outputs default)
QOS_PRESETS = {"sensor_data": SENSOR_QOS, "default": COMMAND_QOS}
_QOS_KEYS = ("reliability", "durability", "depth")


@dataclass
class InputMap:
    """One input: the topic it is read from and how a message becomes its value."""

    name: str
    topic: str
    msgtype: str
    convert: str  # a name in grl/bridge/conversions.py's CONVERSIONS ("field" unless said)
    path: tuple[str, ...]
    leaf: Leaf
    scale: float = 1.0
    offset: float = 0.0
    low: float | None = None
    high: float | None = None
    stale_ms: float = DEFAULT_STALE_MS
    where: Span | None = None
    at: dict[str, Span | None] = field(default_factory=dict)  # each setting's place


@dataclass
class OutputMap:
    """One output: the topic it is published on and the field each part goes to.

    `parts` maps a group's field name (or None for a whole scalar or vector) to the
    message field's path, what that field holds and the scale to multiply by."""

    name: str
    topic: str
    msgtype: str
    parts: dict[str | None, tuple[tuple[str, ...], Leaf, float]] = field(default_factory=dict)
    where: Span | None = None
    at: dict[str, Span | None] = field(default_factory=dict)  # each setting's place


@dataclass
class Profile:
    name: str
    source: str
    stale_ms: float
    inputs: dict[str, InputMap]
    outputs: dict[str, OutputMap]
    qos: dict[str, Qos] = field(default_factory=dict)  # the topics whose profile sets one

    def topics(self) -> list[str]:
        maps: list[InputMap | OutputMap] = [*self.inputs.values(), *self.outputs.values()]
        return sorted({m.topic for m in maps})


def bundled() -> list[str]:
    return sorted(p.stem for p in PROFILES_DIR.glob("*.toml"))


def load_profile(spec: str) -> Profile:
    """A bundled profile by name, or a TOML profile file by path."""
    path = PROFILES_DIR / f"{spec}.toml"
    if "/" in spec or "\\" in spec or spec.endswith(".toml") or not path.exists():
        path = Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        why = e.strerror if isinstance(e, OSError) else "it is not UTF-8 text"
        raise GrlError(
            f"no robot profile {spec!r} ({why}): give a bundled profile "
            f"({', '.join(bundled())}) or a TOML file"
        ) from None
    return parse_profile(text, str(path))


def parse_profile(text: str, source: str = "<profile>") -> Profile:
    """The profile in `text`; `source` names it in error messages."""
    register_source(source, text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        last = text.rstrip("\n").split("\n")
        line, col = (int(m.group(1)), int(m.group(2))) if m else (len(last), len(last[-1]) + 1)
        sentence = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", str(e))
        raise GrlError(f"not TOML: {sentence}", Span(source, line, col, line, col + 1)) from None
    return _Reader(text, source).profile(data)


class _Reader:
    """Builds a Profile from parsed TOML, locating each mistake in the text."""

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.lines = _key_lines(text)

    def error(self, message: str, *keys: str) -> GrlError:
        where = (1, 1, 1)
        for n in range(len(keys), 0, -1):  # the most precise place the text has
            if keys[:n] in self.lines:
                where = self.lines[keys[:n]]
                break
        line, col, width = where
        return GrlError(message, Span(self.source, line, col, line, col + width))

    def span(self, *keys: str) -> Span | None:
        return self.error("", *keys).span

    def places(self, body: dict, *keys: str) -> dict[str, Span | None]:
        """Where each setting of a table is (and each part of its fields)."""
        out = {key: self.span(*keys, key) for key in body}
        for part in body.get("fields", {}) if isinstance(body.get("fields"), dict) else ():
            out[f"fields.{part}"] = self.span(*keys, "fields", part)
        return out

    def profile(self, data: dict) -> Profile:
        self.known(data, _TOP_KEYS, "a profile")
        name = data.get("name", Path(self.source).stem)
        if not isinstance(name, str):
            raise self.error("name must be a string", "name")
        stale = self.number(data, "stale_ms", DEFAULT_STALE_MS, positive=True)
        inputs = {name: self.input(name, b, stale) for name, b in self.tables(data, "inputs")}
        outputs = {name: self.output(name, b, stale) for name, b in self.tables(data, "outputs")}
        types: dict[str, tuple[str, str]] = {}
        for role, maps in (("inputs", inputs), ("outputs", outputs)):
            for m in maps.values():
                seen = types.setdefault(m.topic, (m.msgtype, m.name))
                if seen[0] != m.msgtype:
                    raise self.error(
                        f"the topic {m.topic} carries {seen[0]} for {seen[1]}, "
                        f"so it cannot carry {m.msgtype}: one topic, one type",
                        role,
                        m.name,
                        "type",
                    )
        qos: dict[str, tuple[Qos, str]] = {}
        for role, maps in (("inputs", inputs), ("outputs", outputs)):
            for m in maps.values():
                if "qos" not in m.at:
                    continue
                q = self.qos(
                    data[role][m.name]["qos"],
                    SENSOR_QOS if role == "inputs" else COMMAND_QOS,
                    role,
                    m.name,
                )
                seen_q = qos.setdefault(m.topic, (q, m.name))
                if seen_q[0] != q:
                    raise self.error(
                        f"the topic {m.topic} has another qos for {seen_q[1]}: one topic, one qos",
                        role,
                        m.name,
                        "qos",
                    )
        if not inputs and not outputs:
            raise self.error(
                "the profile maps no inputs and no outputs: add [inputs.NAME] "
                "or [outputs.NAME] tables"
            )
        return Profile(
            name, self.source, stale, inputs, outputs, {t: q for t, (q, _) in qos.items()}
        )

    def tables(self, data: dict, role: str) -> Iterator[tuple[str, dict]]:
        """The [inputs.NAME] or [outputs.NAME] tables: (NAME, its settings) each, each
        checked as it comes."""
        table = data.get(role, {})
        if not isinstance(table, dict):
            raise self.error(f"{role} must be tables: [{role}.NAME]", role)
        for signal, body in table.items():
            if not isinstance(body, dict):
                raise self.error(
                    f"{role}.{signal} must be a table of topic, type, ...", role, signal
                )
            yield signal, body

    def qos(self, value: object, base: Qos, *keys: str) -> Qos:
        """A topic's `qos`: a preset's name or a table over the role's own QoS."""
        if isinstance(value, str):
            if value not in QOS_PRESETS:
                raise self.error(
                    f"unknown qos {value!r}{_did_you_mean(value, QOS_PRESETS)} (presets: "
                    f"{', '.join(QOS_PRESETS)}; or a table of {', '.join(_QOS_KEYS)})",
                    *keys,
                    "qos",
                )
            return QOS_PRESETS[value]
        if not isinstance(value, dict):
            raise self.error(
                f"qos is a preset ({', '.join(QOS_PRESETS)}) or a table "
                '{ reliability = "reliable", durability = "volatile", depth = 10 }',
                *keys,
                "qos",
            )
        self.known(value, _QOS_KEYS, "a qos", *keys, "qos")
        words = {
            "reliability": ("reliable", "best_effort"),
            "durability": ("volatile", "transient_local"),
        }
        for key, allowed in words.items():
            if key in value and value[key] not in allowed:
                raise self.error(
                    f"{key} is {' or '.join(repr(w) for w in allowed)}, not {value[key]!r}",
                    *keys,
                    "qos",
                    key,
                )
        depth = value.get("depth", base.depth)
        if isinstance(depth, bool) or not isinstance(depth, int) or not 1 <= depth <= 10000:
            raise self.error(
                f"depth is a whole number of messages from 1 to 10000, not {depth!r}",
                *keys,
                "qos",
                "depth",
            )
        return Qos(
            reliable=value.get("reliability", "reliable" if base.reliable else "best_effort")
            == "reliable",
            transient_local=value.get(
                "durability", "transient_local" if base.transient_local else "volatile"
            )
            == "transient_local",
            depth=depth,
        )

    def input(self, name: str, body: dict, stale: float) -> InputMap:
        keys = ("inputs", name)
        self.known(body, _INPUT_KEYS, "an input", *keys)
        topic, msgtype = self.topic_and_type(body, *keys)
        convert = body.get("convert", "field")
        conversion = CONVERSIONS.get(convert) if isinstance(convert, str) else None
        if conversion is None:
            raise self.error(
                f"unknown conversion {convert!r}{_did_you_mean(convert, CONVERSIONS)} "
                f"(conversions: {', '.join(CONVERSIONS)})",
                *keys,
                "convert",
            )
        m = InputMap(
            name,
            topic,
            msgtype,
            convert,
            (),
            Leaf("message", msgtype=msgtype),
            stale_ms=self.number(body, "stale_ms", stale, *keys, positive=True),
            where=self.span(*keys),
            at=self.places(body, *keys),
        )
        self.reads(m, conversion, body, *keys)
        self.linear(m, conversion, body, *keys)
        return m

    def reads(self, m: InputMap, conversion: Conversion, body: dict, *keys: str) -> None:
        """Check that the input's message (or its field) is what `conversion` reads."""
        said = f'convert = "{conversion.name}"'
        if conversion.whole:
            if m.msgtype != conversion.reads:
                raise self.error(
                    f"{said} reads a {conversion.reads}, not a {m.msgtype}", *keys, "type"
                )
            if "field" in body:
                short = m.msgtype.rsplit("/", 1)[-1]
                raise self.error(f"{said} reads the whole {short}: leave out field", *keys, "field")
            return
        m.path, m.leaf = self.path(body, m.msgtype, *keys)
        field = f"{'.'.join(m.path)} is {messages.describe(m.leaf)}" + (
            f" ({m.leaf.msgtype})" if m.leaf.msgtype else ""
        )
        if conversion.reads is None and m.leaf.kind not in FIELD_KINDS:
            raise self.error(
                f"{field}: name a number, boolean, string or array field in it", *keys, "field"
            )
        if conversion.reads is not None and m.leaf.msgtype != conversion.reads:
            raise self.error(
                f"convert = {conversion.name!r} reads a {conversion.reads}, and {field}",
                *keys,
                "field",
            )

    def linear(self, m: InputMap, conversion: Conversion, body: dict, *keys: str) -> None:
        """The input's scale, offset, min and max, where its value is a number."""
        numeric = conversion.numeric
        if numeric is None:
            numeric = m.leaf.kind in ("number", "numbers")
        for key in ("scale", "offset", "min", "max"):
            if key in body and not numeric:
                raise self.error(
                    f"{key} applies to numbers; {m.name} reads "
                    + (conversion.reading or messages.describe(m.leaf)),
                    *keys,
                    key,
                )
        m.scale = self.number(body, "scale", 1.0, *keys)
        m.offset = self.number(body, "offset", 0.0, *keys)
        m.low = self.number(body, "min", None, *keys)
        m.high = self.number(body, "max", None, *keys)
        if m.low is not None and m.high is not None and m.low > m.high:
            raise self.error(f"min {m.low:g} is above max {m.high:g}", *keys, "min")

    def output(self, name: str, body: dict, stale: float) -> OutputMap:
        keys = ("outputs", name)
        self.known(body, _OUTPUT_KEYS, "an output", *keys)
        topic, msgtype = self.topic_and_type(body, *keys)
        m = OutputMap(name, topic, msgtype, where=self.span(*keys), at=self.places(body, *keys))
        scale = body.get("scale", 1.0)
        if "fields" in body:  # a group: one message field per group field
            if "field" in body:
                raise self.error(
                    "give field (a scalar or vector output) or fields (a group), not both",
                    *keys,
                    "field",
                )
            fields = body["fields"]
            if not isinstance(fields, dict) or not fields:
                raise self.error(
                    'fields must be a table: { GROUP-FIELD = "message.field" }', *keys, "fields"
                )
            if not isinstance(scale, (dict, int, float)) or isinstance(scale, bool):
                raise self.error(
                    "scale must be a number or a table { GROUP-FIELD = number }", *keys, "scale"
                )
            scales = scale if isinstance(scale, dict) else dict.fromkeys(fields, scale)
            for part in scales:
                if part not in fields:
                    raise self.error(
                        f"scale names {part}, which fields does not map", *keys, "scale"
                    )
            for part, path in fields.items():
                p, leaf = self.path({"field": path}, msgtype, *keys, where=(*keys, "fields", part))
                m.parts[part] = (
                    p,
                    self.carrier(leaf, p, *keys, "fields", part),
                    self.number(scales, part, 1.0, *keys, "scale"),
                )
        else:
            p, leaf = self.path(body, msgtype, *keys)
            m.parts[None] = (
                p,
                self.carrier(leaf, p, *keys, "field"),
                self.number(body, "scale", 1.0, *keys),
            )
        return m

    def carrier(self, leaf: Leaf, path: tuple, *keys: str) -> Leaf:
        if leaf.kind not in ("number", "bool", "string", "numbers"):
            raise self.error(
                f"{'.'.join(path)} is {messages.describe(leaf)}"
                + (f" ({leaf.msgtype})" if leaf.msgtype else "")
                + ": an output goes to a number, boolean, string or array field",
                *keys,
            )
        return leaf

    def topic_and_type(self, body: dict, *keys: str) -> tuple[str, str]:
        for key in ("topic", "type"):
            if key not in body:
                raise self.error(f"{keys[0]}.{keys[1]} needs a {key}", *keys)
            if not isinstance(body[key], str):
                raise self.error(f"{key} must be a string", *keys, key)
        try:
            topic = check_topic(body["topic"])
        except GrlError as e:
            raise self.error(e.message, *keys, "topic") from None
        msgtype = body["type"]
        if not messages.known(msgtype):
            known = list(messages.typestore().fielddefs)
            raise self.error(
                f"unknown message type {msgtype!r}{_did_you_mean(msgtype, known)} "
                "(a ROS 2 type such as std_msgs/msg/Float64)",
                *keys,
                "type",
            )
        return topic, msgtype

    def path(
        self, body: dict, msgtype: str, *keys: str, where: tuple[str, ...] = ()
    ) -> tuple[tuple[str, ...], Leaf]:
        where = where or (*keys, "field")
        text = body.get("field")
        if text is None:
            if "data" in messages.field_names(msgtype):
                text = "data"  # std_msgs/msg/Float64 and the other one-value messages
            else:
                raise self.error(
                    f"{msgtype} is not a one-value message: say which field, "
                    f'field = "..." (its fields: '
                    f"{', '.join(messages.field_names(msgtype))})",
                    *keys,
                )
        if not isinstance(text, str) or not text:
            raise self.error('a field is a path such as "linear.x"', *where)
        try:
            return tuple(text.split(".")), messages.leaf(msgtype, text)
        except GrlError as e:
            raise self.error(e.message, *where) from None

    def number(self, body: dict, key: str, default, *keys: str, positive: bool = False):
        v = body.get(key, default)
        if v is default:
            return v
        if (
            isinstance(v, bool)
            or not isinstance(v, (int, float))
            or v != v
            or abs(v) == float("inf")
        ):
            raise self.error(f"{key} must be a finite number, not {v!r}", *keys, key)
        if positive and v <= 0:
            raise self.error(f"{key} must be positive, not {v!r}", *keys, key)
        return float(v)

    def known(self, body: dict, allowed: tuple, what: str, *keys: str) -> None:
        for key in body:
            if key not in allowed:
                raise self.error(
                    f"{key} is not a setting of {what}"
                    f"{_did_you_mean(key, allowed)} (settings: "
                    f"{', '.join(allowed)})",
                    *keys,
                    key,
                )


def _did_you_mean(word: str, choices) -> str:
    close = difflib.get_close_matches(str(word), list(choices), n=1)
    return f" (did you mean {close[0]}?)" if close else ""


_KEY = r"""(?:[A-Za-z0-9_-]+|"(?:[^"\\]|\\.)*"|'[^']*')"""
_DOTTED = re.compile(rf"\s*({_KEY}(?:\s*\.\s*{_KEY})*)\s*")
_PART = re.compile(_KEY)


def _key_lines(text: str) -> dict[tuple[str, ...], tuple[int, int, int]]:
    """Where each table header and key is: (line, column, width), for error messages.

    tomllib gives values but no positions, so the text is scanned for `[table]`,
    `key = ...` and the keys of one-line inline tables `key = { a = 1 }`."""
    out: dict[tuple[str, ...], tuple[int, int, int]] = {}
    table: tuple[str, ...] = ()
    for n, line in enumerate(text.split("\n"), start=1):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if stripped.startswith("["):
            m = _DOTTED.match(stripped.strip("[]").split("]")[0])
            if m:
                table = _parts(m.group(1))
                out.setdefault(table, (n, indent + 1, len(stripped.split("#")[0].rstrip())))
            continue
        m = _DOTTED.match(line)
        if not m or not line[m.end() :].startswith("="):
            continue
        key = (*table, *_parts(m.group(1)))
        out.setdefault(key, (n, indent + 1, len(m.group(1))))
        rest = line[m.end() + 1 :]
        brace = rest.find("{")
        if brace >= 0:  # the keys of an inline table on this line
            start = m.end() + 1 + brace + 1
            for inner in re.finditer(rf"({_KEY})\s*=", line[start:]):
                out.setdefault(
                    (*key, *_parts(inner.group(1))),
                    (n, start + inner.start() + 1, len(inner.group(1))),
                )
    return out


def _parts(dotted: str) -> tuple[str, ...]:
    return tuple(p.strip("\"'") for p in _PART.findall(dotted))
