"""A profile's per-topic `qos` (grl/bridge/profile.py), and what it means on DDS: a bridge's
input with `durability = "transient_local"` gets the message a latched publisher sent
before the bridge started; without it, an input reads as sensor data and an output as
ROS's default QoS."""

from __future__ import annotations

import pytest

from grl import GrlError, Runtime
from grl.bridge import Bridge, parse_profile
from grl.bridge.middleware import COMMAND_QOS, SENSOR_QOS, Qos

TOPICS = """
[inputs.ready]
topic = "map_ready"
type = "std_msgs/msg/Bool"
{qos}

[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = {{ rotation = "angular.z", translation = "linear.x" }}
"""


def qos_of(line: str) -> dict[str, Qos]:
    return parse_profile(TOPICS.format(qos=line), "robot.toml").qos


def test_without_qos_the_roles_own_apply():
    assert qos_of("") == {}
    assert SENSOR_QOS == Qos(reliable=False, transient_local=False, depth=5)
    assert COMMAND_QOS == Qos(reliable=True, transient_local=False, depth=10)


def test_a_preset_or_a_table_over_the_roles_own():
    assert qos_of('qos = "default"') == {"map_ready": COMMAND_QOS}
    assert qos_of('qos = "sensor_data"') == {"map_ready": SENSOR_QOS}
    assert qos_of("qos = { depth = 1 }") == {"map_ready": Qos(False, False, 1)}
    latched = 'qos = { reliability = "reliable", durability = "transient_local", depth = 1 }'
    assert qos_of(latched) == {"map_ready": Qos(True, True, 1)}


BAD = [
    ('qos = "sensor"', "unknown qos 'sensor' (did you mean sensor_data?) (presets: sensor_data"),
    ("qos = 5", "qos is a preset (sensor_data, default) or a table"),
    ('qos = { reliability = "best-effort" }', "reliability is 'reliable' or 'best_effort'"),
    ('qos = { durability = "latched" }', "durability is 'volatile' or 'transient_local'"),
    ("qos = { depth = 0 }", "depth is a whole number of messages from 1 to 10000, not 0"),
    ("qos = { depth = 2.5 }", "depth is a whole number of messages from 1 to 10000, not 2.5"),
    ("qos = { history = 1 }", "history is not a setting of a qos"),
]


@pytest.mark.parametrize("line, words", BAD)
def test_a_bad_qos_is_refused_at_its_line(line, words):
    with pytest.raises(GrlError) as e:
        qos_of(line)
    message = e.value.format()
    assert message.splitlines()[0].startswith("robot.toml:5:"), message
    assert words in message


def test_one_topic_has_one_qos():
    text = TOPICS.format(qos='qos = "default"') + (
        '\n[inputs.also]\ntopic = "map_ready"\ntype = "std_msgs/msg/Bool"\nqos = "sensor_data"\n'
    )
    with pytest.raises(GrlError) as e:
        parse_profile(text, "robot.toml")
    message = e.value.format()
    line = text.splitlines().index('qos = "sensor_data"') + 1
    assert message.splitlines()[0].startswith(f"robot.toml:{line}:1:"), message
    assert "the topic map_ready has another qos for ready: one topic, one qos" in message


PROGRAM = "(define-input ready #f) (define-output base (rt-vector 0.0 (if ready 100.0 0.0)))"


@pytest.mark.slow
def test_a_transient_local_input_gets_what_was_latched_before_the_bridge(open_dds, dds_peer):
    from dds_peers import Bool, ros_qos, wait_for

    p = dds_peer()
    latch = p.writer("rt/map_ready", Bool, ros_qos(depth=1, transient_local=True))
    latch.write(Bool(True))  # once, before the bridge exists, as a latched topic is
    heard = {}
    for line in ("", 'qos = { reliability = "reliable", durability = "transient_local" }'):
        rt = Runtime(dt=0.05)
        rt.eval(PROGRAM)
        profile = parse_profile(TOPICS.format(qos=line), "robot.toml")
        with Bridge(rt, profile, open_dds()) as bridge:

            def ready(bridge=bridge, rt=rt):
                bridge.step()
                return rt.value("ready")

            heard[line] = wait_for(ready, seconds=3)
    assert heard == {
        "": False,
        'qos = { reliability = "reliable", durability = "transient_local" }': True,
    }
