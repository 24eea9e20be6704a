"""DDS in the test suite talks on 127.0.0.1 only: tests/conftest.py's CYCLONEDDS_URI is in force.

DDS discovery is multicast by default; a participant made without the loopback configuration
would announce itself on the machine's network. These tests fail if the configuration is not
set or not read.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import pytest


def test_the_environment_names_the_loopback_configuration():
    uri = os.environ.get("CYCLONEDDS_URI")
    assert uri, "tests/conftest.py must set CYCLONEDDS_URI"
    general = ET.fromstring(uri).find("Domain/General")
    assert general is not None
    assert [i.get("address") for i in general.iter("NetworkInterface")] == ["127.0.0.1"]
    assert general.findtext("AllowMulticast") == "false"
    peers = ET.fromstring(uri).iter("Peer")
    assert [p.get("address") for p in peers] == ["127.0.0.1"]


# A participant in another process (started with the suite's environment) as this process's
# participant discovers it: its advertised addresses are what cyclonedds made of CYCLONEDDS_URI.
CHILD = """
import sys, time
from cyclonedds.domain import DomainParticipant
dp = DomainParticipant(0)
print("ready", flush=True)
sys.stdin.readline()
"""


@pytest.mark.slow
def test_a_participant_of_the_suite_advertises_only_loopback_addresses():
    from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsParticipant
    from cyclonedds.core import Policy
    from cyclonedds.domain import DomainParticipant

    child = subprocess.Popen(
        [sys.executable, "-c", CHILD], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "ready"
        dp = DomainParticipant(0)
        reader = BuiltinDataReader(dp, BuiltinTopicDcpsParticipant)
        want = Policy.Property("__NetworkAddresses", "")
        pid = Policy.Property("__Pid", "")
        addresses = None
        deadline = time.monotonic() + 10
        while addresses is None and time.monotonic() < deadline:
            for sample in reader.take(N=20):
                if sample.qos[pid].value == str(child.pid):
                    addresses = sample.qos[want].value
            time.sleep(0.05)
        del reader, dp  # deleted now, not at some later collection
        assert addresses is not None, "the child's participant was never discovered"
        listed = addresses.split(",")
        assert listed and all(a.startswith("udp/127.0.0.1:") for a in listed), addresses
    finally:
        child.communicate("\n", timeout=10)
