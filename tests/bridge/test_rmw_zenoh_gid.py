"""grl/bridge/xxh3.py: XXH3-128 as rmw_zenoh hashes a liveliness token's key into its GID.
The expected values are those of the xxhash package (4.1.0, xxHash 0.8), computed once and
written here: every length class of the algorithm (17 to 128 bytes, 129 to 240, longer)."""

from __future__ import annotations

import pytest

from grl.bridge.xxh3 import gid, xxh3_128

DATA = bytes(range(256)) * 40
KNOWN = [  # (length of DATA[:n], xxhash.xxh3_128_hexdigest: the high half first)
    (17, "685bc458b37d057fc06e233df7729217"),
    (32, "25e7c9b3424ceed2457d9566b6fcd697"),
    (33, "02175c3aabb00637e08d84951339de86"),
    (64, "9c6e140a465545e590c1971ddb04ce74"),
    (65, "ebedf05eeadc28f11aee64a1615de88f"),
    (96, "c57556e9ccb97efa6e53ab55b4f5558b"),
    (97, "9b09227e063da5a25b3284a61f91e97d"),
    (128, "14792fc3af88dc6c05321a0b64d67b41"),
    (129, "dd5e74ac6b45f54ebc30b63382b09a3b"),
    (160, "4e95c1cd6dc7bb85c67fcd13c31b09f4"),
    (192, "10c987dc285c756b050f429c4f52b688"),
    (240, "65b5be86da5540e7c92b68e16f83bbb6"),
    (241, "1da1cb61bcb8a2a102e8cd95421c6d02"),
    (1024, "83885e853bb6640ca870f92984398d22"),
    (1025, "e1e508f110763b4678c86e91ee939852"),
    (4096, "03916578969f7a66eb4b7c3707879151"),
]


@pytest.mark.parametrize("n, digest", KNOWN)
def test_xxh3_128_is_xxhashs(n, digest):
    low, high = xxh3_128(DATA[:n])
    assert f"{high:016x}{low:016x}" == digest


def test_a_tokens_gid_is_its_xxh3_low_half_first():
    key = (
        "@ros2_lv/0/5a4aac6936eb046966783fadc975ec89/0/1/MP/%/%/grl/%cmd_vel/"
        "geometry_msgs::msg::dds_::Twist_/"
        "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a/::,10:,:,:,,"
    )
    assert gid(key).hex() == "4406b37406f7b39a8358625dc0f57369"  # xxhash's, bytes LE
    assert gid("@ros2_lv/0/5a4aac6936eb046966783fadc975ec89/0/0/NN/%/%/grl").hex() == (
        "6abd07be4c86b3c4bbeee74845eef79a"
    )


def test_short_inputs_are_refused_not_hashed_wrongly():
    with pytest.raises(ValueError):
        xxh3_128(b"sixteen bytes!!!")
