"""The state layout: one slot of the state vector per value a state element keeps.

The generator lays the slots out (generate.py); the step function carries them (the
runtime keeps a value across relinks by its slot's key, grl/runtime/values.py), and the
assembly of every later redefinition shares them until one renames a slot's key (a
redefined plan's state: regroup.py)."""

from __future__ import annotations


class StateSlot:
    """One slot of the state vector: its key across relinks, its initial value, and
    what its element certainly holds (certain.py), which a kept value must agree with."""

    __slots__ = ("key", "init", "label", "certain")

    def __init__(self, key: tuple, init: object, label: str, certain: str | None = None) -> None:
        self.key = key
        self.init = init
        self.label = label
        self.certain = certain


class StateLayout:
    """The slots in order, and the slot of each state node (by id); `keys()`, the set
    of the slots' keys, made once it is asked for."""

    __slots__ = ("slots", "state_slot", "_keys")

    def __init__(
        self,
        slots: list[StateSlot],
        state_slot: dict[int, int],
        keys: set[tuple] | None = None,
    ) -> None:
        self.slots = slots
        self.state_slot = state_slot
        self._keys = keys

    def keys(self) -> set[tuple]:
        if self._keys is None:
            self._keys = {s.key for s in self.slots}
        return self._keys

    def renamed(self, slots: list[StateSlot], keys: set[tuple]) -> StateLayout:
        """The layout with `slots` (some keys renamed: `keys` are theirs), each node in
        the slot it had."""
        return StateLayout(slots, self.state_slot, keys)
