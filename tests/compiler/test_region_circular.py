"""`(vector-region-circular v start n)` with a constant start: the elements from start
on, wrapped at the vector's end (SPEC's vector operators), whether the generated code
takes them by a list of their indices (up to 32) or by numpy's wrapping take."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime


def region(size: int, start: int, n: int, given: list) -> tuple[list, str]:
    rt = Runtime()
    default = "#f" if isinstance(given[0], bool) else "0.0"
    rt.eval(
        f"(define-input v (make-vector {size} {default}))\n"
        f"(define-output r (vector-region-circular v {start} {n}))\n"
    )
    rt.set_input("v", np.array(given))
    rt.step()
    line = next(x for x in rt.generated_source().splitlines() if "  # r  " in x)
    return rt.value("r").tolist(), line


CASES = [
    (size, n)
    for size in (1, 3, 16)
    for n in (0, 1, 3, 16)
    if n <= size  # longer than the vector: a link error (the last test)
]


@pytest.mark.parametrize("size,n", CASES)
@pytest.mark.parametrize("start", [-20, -17, -1, 0, 2, 15, 16, 40])
def test_the_elements_from_start_wrapped_at_the_end(size, start, n):
    given = [100.0 + 1.5 * i for i in range(size)]
    got, _ = region(size, start, n, given)
    assert got == [given[(start + i) % size] for i in range(n)]


def test_a_short_region_is_taken_by_its_indices_in_the_code():
    got, line = region(16, 15, 3, [float(i) for i in range(16)])
    assert got == [15.0, 0.0, 1.0]
    assert "v" in line and ".take([15, 0, 1])" in line


def test_a_long_region_is_numpys_wrapping_take():
    given = [float(i) for i in range(64)]
    got, line = region(64, 60, 40, given)
    assert got == [given[(60 + i) % 64] for i in range(40)]
    assert "mode='wrap'" in line


def test_booleans_keep_their_type():
    got, _ = region(4, -1, 3, [True, False, False, True])
    assert got == [True, True, False]


def test_longer_than_the_vector_is_a_link_error():
    rt = Runtime()
    with pytest.raises(Exception, match="the length 6 is longer than v, which has 4 elements"):
        rt.eval(
            "(define-input v (make-vector 4 1.0))\n"
            "(define-output r (vector-region-circular v -3 6))\n"
        )
