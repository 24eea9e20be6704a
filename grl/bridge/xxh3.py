"""XXH3-128 (xxHash 0.8's 128-bit XXH3, default secret, seed 0), for the GIDs of rmw_zenoh.

rmw_zenoh gives every node and endpoint the GID XXH3-128 of its liveliness token's key
(its low 64 bits, then its high 64 bits, each little-endian), so grl computes the same
GIDs for its own entities. Written for inputs of more than 16 bytes, which every token
key is; speed does not matter here (one hash per entity, when it is declared).
"""

from __future__ import annotations

M64 = (1 << 64) - 1
P32_1, P32_2, P32_3 = 0x9E3779B1, 0x85EBCA77, 0xC2B2AE3D
P64_1, P64_2, P64_3 = 0x9E3779B185EBCA87, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9
P64_4, P64_5 = 0x85EBCA77C2B2AE63, 0x27D4EB2F165667C5
PRIME_MX1 = 0x165667919E3779F9
SECRET = bytes.fromhex(  # XXH3's default secret, 192 bytes
    "b8fe6c3923a44bbe7c01812cf721ad1cded46de9839097db7240a4a4b7b3671f"
    "cb79e64eccc0e578825ad07dccff7221b8084674f743248ee03590e6813a264c"
    "3c2852bb91c300cb88d0658b1b532ea371644897a20df94e3819ef46a9deacd8"
    "a8fa763fe39c343ff9dcbbc7c70b4f1d8a51e04bcdb45931c89f7ec9d9787364"
    "eac5ac8334d3ebc3c581a0fffa1363eb170ddd51b7f0da49d316552629d4689e"
    "2b16be587d47a1fc8ff8b8d17ad031ce45cb3a8f95160428afd7fbcabb4b407e"
)
STRIPE = 64
LANES = 8


def _u64(data: bytes, at: int) -> int:
    return int.from_bytes(data[at : at + 8], "little")


def _fold(a: int, b: int) -> int:
    """The 128-bit product of two 64-bit numbers, its halves xored."""
    product = a * b
    return (product ^ (product >> 64)) & M64


def _avalanche(h: int) -> int:
    h ^= h >> 37
    h = (h * PRIME_MX1) & M64
    return h ^ (h >> 32)


def _mix16(data: bytes, at: int, secret_at: int) -> int:
    return _fold(
        _u64(data, at) ^ _u64(SECRET, secret_at), _u64(data, at + 8) ^ _u64(SECRET, secret_at + 8)
    )


def _mix32(low: int, high: int, data: bytes, one: int, two: int, secret_at: int) -> tuple:
    low = (low + _mix16(data, one, secret_at)) & M64
    low ^= (_u64(data, two) + _u64(data, two + 8)) & M64
    high = (high + _mix16(data, two, secret_at + 16)) & M64
    high ^= (_u64(data, one) + _u64(data, one + 8)) & M64
    return low, high


def _finish(low: int, high: int, n: int) -> tuple[int, int]:
    h_low = (low + high) & M64
    h_high = (low * P64_1 + high * P64_4 + n * P64_2) & M64
    return _avalanche(h_low), (-_avalanche(h_high)) & M64


def _17to128(data: bytes) -> tuple[int, int]:
    n = len(data)
    low, high = (n * P64_1) & M64, 0
    for k in (3, 2, 1, 0):  # the pairs from the middle out, as far as the length reaches
        if k == 0 or n > 32 * k:
            low, high = _mix32(low, high, data, 16 * k, n - 16 * (k + 1), 32 * k)
    return _finish(low, high, n)


def _129to240(data: bytes) -> tuple[int, int]:
    n = len(data)
    low, high = (n * P64_1) & M64, 0
    for i in range(32, 160, 32):
        low, high = _mix32(low, high, data, i - 32, i - 16, i - 32)
    low, high = _avalanche(low), _avalanche(high)
    for i in range(160, n + 1, 32):
        low, high = _mix32(low, high, data, i - 32, i - 16, 3 + i - 160)
    low, high = _mix32(low, high, data, n - 16, n - 32, 136 - 17 - 16)
    return _finish(low, high, n)


def _accumulate(acc: list[int], data: bytes, at: int, secret_at: int) -> None:
    for lane in range(LANES):
        value = _u64(data, at + 8 * lane)
        key = value ^ _u64(SECRET, secret_at + 8 * lane)
        acc[lane ^ 1] = (acc[lane ^ 1] + value) & M64
        acc[lane] = (acc[lane] + (key & 0xFFFFFFFF) * (key >> 32)) & M64


def _long(data: bytes) -> tuple[int, int]:
    n = len(data)
    acc = [P32_3, P64_1, P64_2, P64_3, P64_4, P32_2, P64_5, P32_1]
    per_block = (len(SECRET) - STRIPE) // 8
    block = STRIPE * per_block
    blocks = (n - 1) // block
    for b in range(blocks):
        for s in range(per_block):
            _accumulate(acc, data, b * block + s * STRIPE, 8 * s)
        for lane in range(LANES):  # scramble
            a = acc[lane] ^ (acc[lane] >> 47) ^ _u64(SECRET, len(SECRET) - STRIPE + 8 * lane)
            acc[lane] = (a * P32_1) & M64
    for s in range(((n - 1) - block * blocks) // STRIPE):
        _accumulate(acc, data, blocks * block + s * STRIPE, 8 * s)
    _accumulate(acc, data, n - STRIPE, len(SECRET) - STRIPE - 7)

    def merge(secret_at: int, start: int) -> int:
        total = start
        for i in range(4):
            total += _fold(
                acc[2 * i] ^ _u64(SECRET, secret_at + 16 * i),
                acc[2 * i + 1] ^ _u64(SECRET, secret_at + 16 * i + 8),
            )
        return _avalanche(total & M64)

    return merge(11, (n * P64_1) & M64), merge(len(SECRET) - 64 - 11, ~(n * P64_2) & M64)


def xxh3_128(data: bytes) -> tuple[int, int]:
    """(low 64 bits, high 64 bits) of XXH3-128 of `data` (more than 16 bytes)."""
    if len(data) <= 16:
        raise ValueError("xxh3_128 here takes more than 16 bytes (every token key has)")
    if len(data) <= 128:
        return _17to128(data)
    if len(data) <= 240:
        return _129to240(data)
    return _long(data)


def gid(key: str) -> bytes:
    """rmw_zenoh's GID of an entity: XXH3-128 of its token key, low half first, LE."""
    low, high = xxh3_128(key.encode())
    return low.to_bytes(8, "little") + high.to_bytes(8, "little")
