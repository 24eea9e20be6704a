"""The run-time primitives grouped by what they give: one home for these tables,
read by the compiler (type inference, code) and by the behavior library."""

ARITHMETIC = {
    "+",
    "-",
    "*",
    "/",
    "quotient",
    "remainder",
    "modulo",
    "abs",
    "min",
    "max",
    "floor",
    "ceiling",
    "round",
    "truncate",
    "sqrt",
    "exp",
    "log",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "expt",
    "square",
    "exact",
    "inexact",
    "clamp",
}
"""Numbers in, numbers out, element-wise over vectors."""

COMPARISONS = {"=", "<", ">", "<=", ">=", "zero?", "positive?", "negative?", "even?", "odd?"}
"""Numbers in, booleans out, element-wise over vectors."""

PREDICATES = {"not", "eq?", "eqv?", "equal?"}
"""Any values in, a boolean out."""

REDUCERS = {
    "vector-max": "number",
    "vector-min": "number",
    "vector-arg-max": "number",
    "vector-arg-min": "number",
    "vector-ref": "number",
    "vector-length": "number",
    "vector-min-region": "number",
    "vector-reduce": "any",
}
"""A vector in, a scalar out (with the type of the result)."""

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

NODE_ARITY = {**VECTOR_ARITY, "vector-reduce": (2, 2), "if": (3, 3), "call": (0, None)}
"""Inputs of a network node where they differ from the Scheme call's arguments (the
other primitives: their own arity): a fold's node holds (init, vector), its procedure
aside; a multiplexer (test, then, else); a lifted call any number."""
