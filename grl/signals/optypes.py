"""The run-time primitives grouped by what they give: one home for these tables,
read by the compiler (type inference, code) and by the behavior library."""

ARITHMETIC = {"+", "-", "*", "/", "quotient", "remainder", "modulo", "abs", "min", "max",
              "floor", "ceiling", "round", "truncate", "sqrt", "exp", "log", "sin", "cos",
              "tan", "asin", "acos", "atan", "expt", "square", "exact", "inexact", "clamp"}
"""Numbers in, numbers out, element-wise over vectors."""

COMPARISONS = {"=", "<", ">", "<=", ">=", "zero?", "positive?", "negative?", "even?", "odd?"}
"""Numbers in, booleans out, element-wise over vectors."""

PREDICATES = {"not", "eq?", "eqv?", "equal?"}
"""Any values in, a boolean out."""

REDUCERS = {"vector-max": "number", "vector-min": "number", "vector-arg-max": "number",
            "vector-arg-min": "number", "vector-ref": "number", "vector-length": "number",
            "vector-min-region": "number", "vector-reduce": "any"}
"""A vector in, a scalar out (with the type of the result)."""
