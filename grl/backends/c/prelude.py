"""The C functions generated code calls, each the C twin of what the Python step
function does (grl/compiler/support.py and the operators' code); a program's source
holds only those it calls (`prelude(text)`), so it compiles warning-free."""

from __future__ import annotations

import re

HELPERS = {
    "grl_divide": """
static inline grl_real grl_divide(int64_t a, int64_t b, int *err, int code) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    if (b == -1) return -(grl_real)a;  /* INT64_MIN / -1 overflows */
    return a % b == 0 ? (grl_real)(a / b) : (grl_real)a / (grl_real)b;
}""",
    "grl_round": """
static inline grl_real grl_round(grl_real x) {
#if defined(__AVR__)  /* avr-libc has no nearbyint: half to even by hand */
    grl_real r = floor(x), d = x - r;
    if (d > 0.5 || (d == 0.5 && fmod(r, 2) != 0)) r += 1;
    return r == 0 ? copysign(r, x) : r;
#else
    return nearbyint(x);  /* half to even, the default rounding mode, as Scheme's round */
#endif
}""",
    "grl_region_start": """
static inline int64_t grl_region_start(int64_t s, int64_t k, int64_t n, int *err, int code) {
    if (k < 1 || s < 0 || s > n - k) { if (!*err) *err = code; return 0; }  /* start, length */
    return s;
}""",
    "grl_region_length": """
static inline int64_t grl_region_length(int64_t length, int64_t n) {
    return length < 1 || length > n ? 1 : length;  /* the cycle fails then: read one */
}""",
    "grl_quotient": """
static inline int64_t grl_quotient(int64_t a, int64_t b, int *err, int code, int beyond) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    if (b == -1 && a == INT64_MIN) { if (!*err) *err = beyond; return 0; }
    return a / b;
}""",
    "grl_remainder": """
static inline int64_t grl_remainder(int64_t a, int64_t b, int *err, int code) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    return b == -1 ? 0 : a % b;  /* INT64_MIN % -1 overflows */
}""",
    "grl_modulo": """
static inline int64_t grl_modulo(int64_t a, int64_t b, int *err, int code) {
    int64_t r;
    if (b == 0) { if (!*err) *err = code; return 0; }
    r = b == -1 ? 0 : a % b;
    return (r != 0 && ((r < 0) != (b < 0))) ? r + b : r;
}""",
    "grl_iabs": """
static inline int64_t grl_iabs(int64_t a, int *err, int code) {
    if (a == INT64_MIN) { if (!*err) *err = code; return 0; }
    return a < 0 ? -a : a;
}""",
    "grl_ineg": """
static inline int64_t grl_ineg(int64_t a, int *err, int code) {
    if (a == INT64_MIN) { if (!*err) *err = code; return 0; }
    return -a;
}""",
    "grl_iadd": """
static inline int64_t grl_iadd(int64_t a, int64_t b, int *err, int code) {
    int64_t r = (int64_t)((uint64_t)a + (uint64_t)b);  /* unsigned: no overflow to assume */
    if (((a ^ r) & (b ^ r)) < 0) { if (!*err) *err = code; return 0; }  /* r's sign is neither */
    return r;
}""",
    "grl_isub": """
static inline int64_t grl_isub(int64_t a, int64_t b, int *err, int code) {
    int64_t r = (int64_t)((uint64_t)a - (uint64_t)b);
    if (((a ^ b) & (a ^ r)) < 0) { if (!*err) *err = code; return 0; }  /* a, b differ; r, a */
    return r;
}""",
    "grl_imul": """
static inline int64_t grl_imul(int64_t a, int64_t b, int *err, int code) {
    if (a > 0 ? (b > 0 ? a > INT64_MAX / b : b < INT64_MIN / a)
              : (b > 0 ? a < INT64_MIN / b : (a != 0 && b < INT64_MAX / a))) {
        if (!*err) *err = code;
        return 0;
    }
    return a * b;
}""",
    "grl_vmin": """
static inline grl_real grl_vmin(grl_real a, grl_real b) {
    return (a != a || b != b) ? (grl_real)NAN : (b < a ? b : a);
}""",
    "grl_vmax": """
static inline grl_real grl_vmax(grl_real a, grl_real b) {
    return (a != a || b != b) ? (grl_real)NAN : (b > a ? b : a);
}""",
    "grl_ipow": """
static inline int64_t grl_ipow(int64_t a, int64_t e, int *err, int code) {
    int64_t r = 1;
    while (e-- > 0 && !*err) r = grl_imul(r, a, err, code);
    return r;
}""",
    "grl_index": """
static inline int64_t grl_index(int64_t i, int64_t n, int *err, int code) {
    if (i < 0 || i >= n) { if (!*err) *err = code; return 0; }
    return i;
}""",
    "grl_wrap": """
static inline int64_t grl_wrap(int64_t i, int64_t n) {
    int64_t r = i % n;
    return r < 0 ? r + n : r;
}""",
    "grl_integrate": """
/* One step of Neumaier's compensated sum: value = sum + compensation. */
static inline void grl_integrate(grl_real *sum, grl_real *comp, grl_real s, grl_real c,
                                 grl_real y) {
    grl_real t = s + y;
    *sum = t;
    if (!isfinite(t)) *comp = 0;  /* an infinite sum has nothing to compensate */
    else if (fabs(s) >= fabs(y)) *comp = c + ((s - t) + y);
    else *comp = c + ((y - t) + s);
}""",
}
_TYPES = {"r": "grl_real", "i": "int64_t", "b": "bool"}
_NAN = {"r": True, "i": False, "b": False}


def _typed() -> dict[str, str]:
    """The helpers written once for each C type: min and max by Python's builtin rule,
    clamp, the least and most element (a NaN wins, as numpy's), the folds of min and max
    (Scheme's: the first of equals), the index of the first least or most element."""
    out = {}
    for k in "ri":
        t = _TYPES[k]
        for name, cmp in (("min", "<"), ("max", ">")):
            out[f"grl_{name}_{k}"] = (
                f"static inline {t} grl_{name}_{k}({t} a, {t} b) {{ return b {cmp} a ? b : a; }}"
            )
        out[f"grl_clamp_{k}"] = f"""
static inline {t} grl_clamp_{k}({t} x, {t} lo, {t} hi) {{
    {t} m = lo > x ? lo : x;
    return hi < m ? hi : m;
}}"""
    for k, t in _TYPES.items():
        for which, cmp, fold in (("least", "<", "min"), ("most", ">", "max")):
            nan = "v[i] != v[i] || " if _NAN[k] else ""
            if k != "b":
                out[f"grl_{which}_{k}"] = f"""
static inline {t} grl_{which}_{k}(const {t} *v, int n) {{
    {t} m = v[0];
    int i;
    for (i = 1; i < n; i++) if ({nan}v[i] {cmp} m) m = v[i];
    return m;
}}"""
                first_nan = (
                    "    if (first != first || m != m) return (grl_real)NAN;\n" if _NAN[k] else ""
                )
                out[f"grl_fold_{fold}_{k}"] = f"""
static inline {t} grl_fold_{fold}_{k}({t} first, const {t} *v, int n) {{
    {t} m;
    if (n == 0) return first;
    m = grl_{which}_{k}(v, n);
{first_nan}    return m {cmp} first ? m : first;
}}"""
            at_nan = "        if (v[k] != v[k]) return k;\n" if _NAN[k] else ""
            first = "    if (v[0] != v[0]) return 0;\n" if _NAN[k] else ""
            out[f"grl_arg{which}_{k}"] = f"""
static inline int64_t grl_arg{which}_{k}(const {t} *v, int n) {{
    int64_t at = 0;
    int k;
{first}    for (k = 1; k < n; k++) {{
{at_nan}        if (v[k] {cmp} v[at]) at = k;
    }}
    return at;
}}"""
    out["grl_least_b"] = """
static inline bool grl_least_b(const bool *v, int n) {
    int i;
    for (i = 0; i < n; i++) if (!v[i]) return false;
    return true;
}"""
    out["grl_most_b"] = """
static inline bool grl_most_b(const bool *v, int n) {
    int i;
    for (i = 0; i < n; i++) if (v[i]) return true;
    return false;
}"""
    for fn, bad in (
        ("sqrt", "x < 0"),
        ("log", "x < 0"),
        ("asin", "x < -1 || x > 1"),
        ("acos", "x < -1 || x > 1"),
    ):  # a complex result: the cycle fails (nodes.COMPLEX)
        out[f"grl_{fn}_real"] = f"""
static inline grl_real grl_{fn}_real(grl_real x, int *err, int code) {{
    if ({bad}) {{ if (!*err) *err = code; return 0; }}
    return {fn}(x);
}}"""
    out["grl_expt_real"] = """
static inline grl_real grl_expt_real(grl_real a, grl_real b, int *err, int code) {
    if (a < 0 && isfinite(b) && b != floor(b)) { if (!*err) *err = code; return 0; }
    return pow(a, b);
}"""
    return out


HELPERS.update(_typed())
_NEEDS = {
    "grl_ipow": ["grl_imul"],
    "grl_fold_min_r": ["grl_least_r"],
    "grl_fold_max_r": ["grl_most_r"],
    "grl_fold_min_i": ["grl_least_i"],
    "grl_fold_max_i": ["grl_most_i"],
}


# <math.h>'s functions of double the helpers call: their float variants under --float
_MATH = re.compile(
    r"\b(pow|floor|fabs|sqrt|exp|log|sin|cos|tan|asin|acos|atan2?|fmod|nearbyint|copysign)\("
)


def prelude(text: str, single: bool = False) -> str:
    """The helpers `text` calls, each after those it calls (`single`: reals are float)."""
    used = set(re.findall(r"\bgrl_[a-z_]+\b", text)) & set(HELPERS)
    for name in list(used):
        used.update(_NEEDS.get(name, ()))
    code = "\n\n".join(code.strip() for name, code in HELPERS.items() if name in used)
    return _MATH.sub(r"\1f(", code) if single else code
