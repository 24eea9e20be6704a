"""The C functions generated code calls, each the C twin of what the Python step
function does (grl/compiler/support.py and the operators' code); a program's source
holds only those it calls (`prelude(text)`), so it compiles warning-free."""

from __future__ import annotations

import re

HELPERS = {
    "grl_divide": """
static inline grl_real grl_divide(int64_t a, int64_t b, int *err, int code) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    return a % b == 0 ? (grl_real)(a / b) : (grl_real)a / (grl_real)b;
}""",
    "grl_quotient": """
static inline int64_t grl_quotient(int64_t a, int64_t b, int *err, int code) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    return a / b;
}""",
    "grl_remainder": """
static inline int64_t grl_remainder(int64_t a, int64_t b, int *err, int code) {
    if (b == 0) { if (!*err) *err = code; return 0; }
    return a % b;
}""",
    "grl_modulo": """
static inline int64_t grl_modulo(int64_t a, int64_t b, int *err, int code) {
    int64_t r;
    if (b == 0) { if (!*err) *err = code; return 0; }
    r = a % b;
    return (r != 0 && ((r < 0) != (b < 0))) ? r + b : r;
}""",
    "grl_iabs": """
static inline int64_t grl_iabs(int64_t a) { return a < 0 ? -a : a; }""",
    "grl_min_r": """
static inline grl_real grl_min_r(grl_real a, grl_real b) { return b < a ? b : a; }""",
    "grl_max_r": """
static inline grl_real grl_max_r(grl_real a, grl_real b) { return b > a ? b : a; }""",
    "grl_min_i": """
static inline int64_t grl_min_i(int64_t a, int64_t b) { return b < a ? b : a; }""",
    "grl_max_i": """
static inline int64_t grl_max_i(int64_t a, int64_t b) { return b > a ? b : a; }""",
    "grl_vmin": """
static inline grl_real grl_vmin(grl_real a, grl_real b) {
    return (a != a || b != b) ? (grl_real)NAN : (b < a ? b : a);
}""",
    "grl_vmax": """
static inline grl_real grl_vmax(grl_real a, grl_real b) {
    return (a != a || b != b) ? (grl_real)NAN : (b > a ? b : a);
}""",
    "grl_clamp_r": """
static inline grl_real grl_clamp_r(grl_real x, grl_real lo, grl_real hi) {
    grl_real m = lo > x ? lo : x;
    return hi < m ? hi : m;
}""",
    "grl_clamp_i": """
static inline int64_t grl_clamp_i(int64_t x, int64_t lo, int64_t hi) {
    int64_t m = lo > x ? lo : x;
    return hi < m ? hi : m;
}""",
    "grl_ipow": """
static inline int64_t grl_ipow(int64_t a, int64_t e) {
    int64_t r = 1;
    while (e-- > 0) r *= a;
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
    "grl_least_r": """
static inline grl_real grl_least_r(const grl_real *v, int n) {
    grl_real m = v[0];
    int i;
    for (i = 1; i < n; i++) if (v[i] != v[i] || v[i] < m) m = v[i];
    return m;
}""",
    "grl_most_r": """
static inline grl_real grl_most_r(const grl_real *v, int n) {
    grl_real m = v[0];
    int i;
    for (i = 1; i < n; i++) if (v[i] != v[i] || v[i] > m) m = v[i];
    return m;
}""",
    "grl_least_i": """
static inline int64_t grl_least_i(const int64_t *v, int n) {
    int64_t m = v[0];
    int i;
    for (i = 1; i < n; i++) if (v[i] < m) m = v[i];
    return m;
}""",
    "grl_most_i": """
static inline int64_t grl_most_i(const int64_t *v, int n) {
    int64_t m = v[0];
    int i;
    for (i = 1; i < n; i++) if (v[i] > m) m = v[i];
    return m;
}""",
    "grl_least_b": """
static inline bool grl_least_b(const bool *v, int n) {
    int i;
    for (i = 0; i < n; i++) if (!v[i]) return false;
    return true;
}""",
    "grl_most_b": """
static inline bool grl_most_b(const bool *v, int n) {
    int i;
    for (i = 0; i < n; i++) if (v[i]) return true;
    return false;
}""",
    "grl_fold_min_r": """
static inline grl_real grl_fold_min_r(grl_real first, const grl_real *v, int n) {
    grl_real m;
    if (n == 0) return first;
    m = grl_least_r(v, n);
    if (first != first || m != m) return (grl_real)NAN;
    return m < first ? m : first;
}""",
    "grl_fold_max_r": """
static inline grl_real grl_fold_max_r(grl_real first, const grl_real *v, int n) {
    grl_real m;
    if (n == 0) return first;
    m = grl_most_r(v, n);
    if (first != first || m != m) return (grl_real)NAN;
    return m > first ? m : first;
}""",
    "grl_fold_min_i": """
static inline int64_t grl_fold_min_i(int64_t first, const int64_t *v, int n) {
    int64_t m;
    if (n == 0) return first;
    m = grl_least_i(v, n);
    return m < first ? m : first;
}""",
    "grl_fold_max_i": """
static inline int64_t grl_fold_max_i(int64_t first, const int64_t *v, int n) {
    int64_t m;
    if (n == 0) return first;
    m = grl_most_i(v, n);
    return m > first ? m : first;
}""",
    "grl_argmost_r": """
static inline int64_t grl_argmost_r(const grl_real *v, int n) {
    int64_t at = 0;
    int k;
    if (v[0] != v[0]) return 0;
    for (k = 1; k < n; k++) {
        if (v[k] != v[k]) return k;
        if (v[k] > v[at]) at = k;
    }
    return at;
}""",
    "grl_argmost_i": """
static inline int64_t grl_argmost_i(const int64_t *v, int n) {
    int64_t at = 0;
    int k;
    for (k = 1; k < n; k++) {
        if (v[k] > v[at]) at = k;
    }
    return at;
}""",
    "grl_argmost_b": """
static inline int64_t grl_argmost_b(const bool *v, int n) {
    int64_t at = 0;
    int k;
    for (k = 1; k < n; k++) {
        if (v[k] > v[at]) at = k;
    }
    return at;
}""",
    "grl_argleast_r": """
static inline int64_t grl_argleast_r(const grl_real *v, int n) {
    int64_t at = 0;
    int k;
    if (v[0] != v[0]) return 0;
    for (k = 1; k < n; k++) {
        if (v[k] != v[k]) return k;
        if (v[k] < v[at]) at = k;
    }
    return at;
}""",
    "grl_argleast_i": """
static inline int64_t grl_argleast_i(const int64_t *v, int n) {
    int64_t at = 0;
    int k;
    for (k = 1; k < n; k++) {
        if (v[k] < v[at]) at = k;
    }
    return at;
}""",
    "grl_argleast_b": """
static inline int64_t grl_argleast_b(const bool *v, int n) {
    int64_t at = 0;
    int k;
    for (k = 1; k < n; k++) {
        if (v[k] < v[at]) at = k;
    }
    return at;
}""",
    "grl_sqrt_real": """
static inline grl_real grl_sqrt_real(grl_real x, int *err, int code) {
    if (x < 0) { if (!*err) *err = code; return 0; }
    return sqrt(x);
}""",
    "grl_log_real": """
static inline grl_real grl_log_real(grl_real x, int *err, int code) {
    if (x < 0) { if (!*err) *err = code; return 0; }
    return log(x);
}""",
    "grl_asin_real": """
static inline grl_real grl_asin_real(grl_real x, int *err, int code) {
    if (x < -1 || x > 1) { if (!*err) *err = code; return 0; }
    return asin(x);
}""",
    "grl_acos_real": """
static inline grl_real grl_acos_real(grl_real x, int *err, int code) {
    if (x < -1 || x > 1) { if (!*err) *err = code; return 0; }
    return acos(x);
}""",
    "grl_expt_real": """
static inline grl_real grl_expt_real(grl_real a, grl_real b, int *err, int code) {
    if (a < 0 && isfinite(b) && b != floor(b)) { if (!*err) *err = code; return 0; }
    return pow(a, b);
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
_NEEDS = {
    "grl_fold_min_r": ["grl_least_r"],
    "grl_fold_max_r": ["grl_most_r"],
    "grl_fold_min_i": ["grl_least_i"],
    "grl_fold_max_i": ["grl_most_i"],
}


def prelude(text: str) -> str:
    """The helpers `text` calls, each after those it calls."""
    used = set(re.findall(r"\bgrl_[a-z_]+\b", text)) & set(HELPERS)
    for name in list(used):
        used.update(_NEEDS.get(name, ()))
    return "\n\n".join(code.strip() for name, code in HELPERS.items() if name in used)
