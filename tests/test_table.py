"""grl/table.py's `Table`, which every growing table of grl is (docs/architecture.md, "Where
to add each kind of thing"): refusing or replacing a name, the hooks, `added`."""

from __future__ import annotations

from typing import NamedTuple

import pytest

from grl.table import Table


class Thing(NamedTuple):
    name: str
    size: int = 0


def test_entries_keep_their_order_and_are_looked_up_by_name():
    table = Table[Thing]("thing")
    a, b = table.add(Thing("a", 1)), table.add(Thing("b", 2))
    assert list(table) == ["a", "b"] and list(table.entries.values()) == [a, b]
    assert table["b"] is b and table.get("a") is a and table.get("c") is None
    assert "a" in table and "c" not in table and len(table) == 2


def test_a_name_already_there_is_refused_and_the_table_is_unchanged():
    table = Table[Thing]("thing")
    first = table.add(Thing("a", 1))
    with pytest.raises(ValueError, match=r"^thing a is already defined$"):
        table.add(Thing("a", 2))
    assert table["a"] is first and len(table) == 1


def test_a_replace_table_replaces_in_place():
    table = Table[Thing]("thing", replace=True)
    table.add(Thing("a", 1))
    table.add(Thing("b", 2))
    table.add(Thing("a", 3))
    assert list(table.entries.values()) == [Thing("a", 3), Thing("b", 2)]


def test_remove_takes_an_entry_out_and_a_missing_one_is_a_key_error():
    table = Table[Thing]("thing")
    table.add(Thing("a"))
    table.remove("a")
    assert "a" not in table
    with pytest.raises(KeyError):
        table.remove("a")


def test_on_add_refuses_before_the_entry_goes_in_and_on_remove_follows():
    seen: list[str] = []

    def adding(t: Thing) -> None:
        if t.size < 0:
            raise ValueError(f"thing {t.name}: a size is not negative")
        seen.append(f"+{t.name}")

    table = Table[Thing]("thing", on_add=adding, on_remove=lambda t: seen.append(f"-{t.name}"))
    with pytest.raises(ValueError, match="a size is not negative"):
        table.add(Thing("a", -1))
    assert "a" not in table and seen == []
    table.add(Thing("a", 1))
    with pytest.raises(ValueError, match="already defined"):
        table.add(Thing("a", 2))  # the duplicate check comes first: the hook is not called
    table.remove("a")
    assert seen == ["+a", "-a"]


def test_added_puts_the_table_back_even_after_an_error():
    table = Table[Thing]("thing")
    table.add(Thing("a"))
    with pytest.raises(RuntimeError), table.added(Thing("b")) as b:
        assert table["b"] is b
        raise RuntimeError
    assert list(table) == ["a"]


def test_added_in_a_replace_table_puts_back_what_it_replaced():
    table = Table[Thing]("thing", replace=True)
    table.add(Thing("a", 1))
    table.add(Thing("b", 2))
    with table.added(Thing("a", 9)):
        assert table["a"] == Thing("a", 9)
    assert list(table.entries.values()) == [Thing("a", 1), Thing("b", 2)]
