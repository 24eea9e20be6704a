"""The arity of the vector operations of SPEC §5 as Scheme procedures (vectors.py).
What the compiler knows of each run-time operator (its node's arity, type inference and
code) is its entry in grl/compiler/operators.py's table."""

VECTOR_ARITY = {
    "vector-max": (1, 1),
    "vector-min": (1, 1),
    "vector-arg-max": (1, 1),
    "vector-arg-min": (1, 1),
    "vector-ref": (2, 2),
    "vector-length": (1, 1),
    "vector-region": (3, 3),
    "vector-region-circular": (3, 3),
    "vector-min-region": (3, 3),
    "vector-reduce": (3, 3),
    "vector": (0, None),
}
"""(fewest, most) arguments of the vector operations of SPEC §5, as Scheme calls them."""
