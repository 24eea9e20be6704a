"""signals: the objects a GRL program builds at compile time. Signals and cells
(signal.py), the signal table with its transactions and state keys (table.py), lifting
of primitives and conditionals onto signals (lifting.py), the vector operations
(vectors.py), the definition forms (`define-signal`, `define-input`, state elements,
groups: forms.py), the state-machine element protocol through which actions and plans
reach the compiler and the runtime (machine.py), and the registry of the libraries
(behaviors, plans) installed into each interpreter (library.py)."""
