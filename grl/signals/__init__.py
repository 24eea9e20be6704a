"""signals: the objects a GRL program builds at compile time. Signals and cells
(signal.py), the signal table with its transactions and state keys (table.py), lifting
of primitives and conditionals onto signals (lifting.py), vectors (vectors.py), the
operators' type tables (optypes.py), and the definition forms (`define-signal`,
`define-input`, state elements, groups: forms.py)."""
