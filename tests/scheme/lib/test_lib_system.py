"""R7RS 6.14 system interface: exit, time, features, the process context."""

from __future__ import annotations

import pytest
from scheme_cases import Sy, prim, scm


def _exit_code(*args):
    from grl.scheme.lib.system import SchemeExit

    with pytest.raises(SchemeExit) as info:
        prim("exit")(*args)
    return info.value.code


@pytest.mark.parametrize(("args", "code"), [((), 0), ((True,), 0), ((False,), 1), ((3,), 3)])
def test_exit_codes(args, code):
    assert _exit_code(*args) == code


def test_exit_is_not_a_scheme_error():
    from grl.errors import SchemeError
    from grl.scheme.lib.system import SchemeExit

    assert not issubclass(SchemeExit, SchemeError)
    assert not issubclass(SchemeExit, Exception)  # an `except Exception` must not swallow it
    with pytest.raises(SchemeExit) as info:
        prim("emergency-exit")(2)
    assert info.value.code == 2 and info.value.emergency


def test_time():
    s1, j1 = prim("current-second")(), prim("current-jiffy")()
    s2, j2 = prim("current-second")(), prim("current-jiffy")()
    assert type(s1) is float and s2 >= s1
    assert type(j1) is int and j2 >= j1
    assert prim("jiffies-per-second")() == 1_000_000_000


def test_features():
    from grl.reader.datum import list_to_python

    names = list_to_python(prim("features")())
    for f in ("r7rs", "exact-closed", "ratios", "full-unicode", "grl"):
        assert scm(Sy(f)) in names


def test_environment(monkeypatch):
    monkeypatch.setenv("GRL_TEST_VARIABLE", "value")
    assert prim("get-environment-variable")(scm("GRL_TEST_VARIABLE")).s == "value"
    assert prim("get-environment-variable")(scm("GRL_SURELY_UNSET_VARIABLE")) is False
    pairs = prim("get-environment-variables")()
    assert any(p.car.s == "GRL_TEST_VARIABLE" for p in pairs)
    assert all(type(a.s) is str for a in prim("command-line")())
