"""The harness: a C `main` that replays recorded inputs through the generated step
function and prints a trace, so the C back end can be compared with the Python one
number for number. It reads, on stdin, the CSV `grl sim --record X.csv` writes (a
`cycle,time` header and one column per input, values written as Scheme writes them)
and prints the CSV `grl run FILE --inputs X.csv` prints: `cycle,time` and one column
per output, each value as Scheme's `write` gives it (floats in the shortest digits that
read back, groups as `(rt-vector r t)`). Like `grl run`, a cycle's time is cycle × dt,
with dt the recording's own step (the second row's time less the first's)."""

from __future__ import annotations

import re

from .program import CProgram, Field, Output

_RUNTIME = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A float as Scheme writes it: the shortest digits that read back, always with a
 * point, an exponent without + or leading zeros (1.0, -0.0, 1.5e-7, 1.0e21, +inf.0). */
static inline void put_real(double x) {
    char digits[40], out[64];
    int p, exp10, n, i, k = 0;
    const char *m;
    if (x != x) { fputs("+nan.0", stdout); return; }
    if (isinf(x)) { fputs(x > 0 ? "+inf.0" : "-inf.0", stdout); return; }
    for (p = 1; p <= 17; p++) {
        snprintf(digits, sizeof digits, "%.*e", p - 1, x);
        if (strtod(digits, NULL) == x) break;
    }
    m = digits;
    if (*m == '-') out[k++] = *m++;
    exp10 = atoi(strchr(m, 'e') + 1);
    n = 0;
    {   /* the significant digits, without the point */
        char sig[24];
        for (i = 0; m[i] && m[i] != 'e'; i++) if (m[i] != '.') sig[n++] = m[i];
        while (n > 1 && sig[n - 1] == '0') n--;
        sig[n] = 0;
        if (exp10 >= -4 && exp10 < 16) {  /* fixed notation, as Python's repr */
            if (exp10 < 0) {
                out[k++] = '0'; out[k++] = '.';
                for (i = 1; i < -exp10; i++) out[k++] = '0';
                for (i = 0; i < n; i++) out[k++] = sig[i];
            } else {
                for (i = 0; i <= exp10; i++) out[k++] = i < n ? sig[i] : '0';
                out[k++] = '.';
                if (n > exp10 + 1) for (i = exp10 + 1; i < n; i++) out[k++] = sig[i];
                else out[k++] = '0';
            }
            out[k] = 0;
        } else {
            out[k++] = sig[0]; out[k++] = '.';
            if (n > 1) for (i = 1; i < n; i++) out[k++] = sig[i];
            else out[k++] = '0';
            sprintf(out + k, "e%d", exp10);
        }
    }
    fputs(out, stdout);
}

static inline void put_int(int64_t x) { printf("%lld", (long long)x); }

static inline void put_bool(bool x) { fputs(x ? "#t" : "#f", stdout); }

static int line_no = 1;

static void fail(const char *what, const char *field) {
    fprintf(stderr, "error: <stdin>:%d: %s%s%s\n", line_no, what, field ? ": " : "",
            field ? field : "");
    exit(1);
}

/* One CSV field of `line` from *at (RFC 4180 quotes), into buf. */
static int next_field(const char **at, char *buf, size_t size) {
    const char *s = *at;
    size_t n = 0;
    if (!s) return 0;
    if (*s == '"') {
        s++;
        while (*s && !(*s == '"' && s[1] != '"')) {
            if (*s == '"') s++;
            if (n + 1 < size) buf[n++] = *s;
            s++;
        }
        if (*s == '"') s++;
    } else {
        while (*s && *s != ',' && *s != '\n' && *s != '\r') {
            if (n + 1 < size) buf[n++] = *s;
            s++;
        }
    }
    buf[n] = 0;
    *at = *s == ',' ? s + 1 : NULL;
    return 1;
}

static double get_real(const char *text) {
    char *end;
    double x;
    if (!strcmp(text, "+nan.0") || !strcmp(text, "-nan.0")) return NAN;
    if (!strcmp(text, "+inf.0")) return INFINITY;
    if (!strcmp(text, "-inf.0")) return -INFINITY;
    x = strtod(text, &end);
    if (end == text) fail("not a number", text);
    return x;
}

static inline int64_t get_int(const char *text) {
    char *end;
    long long x = strtoll(text, &end, 10);
    if (end == text || *end) fail("not an exact integer", text);
    return (int64_t)x;
}

static inline bool get_bool(const char *text) {
    if (!strcmp(text, "#t") || !strcmp(text, "#true")) return true;
    if (!strcmp(text, "#f") || !strcmp(text, "#false")) return false;
    fail("not a boolean", text);
    return false;
}

/* The elements of a vector `#(a b c)`, each given to `put` in turn. */
static inline void get_vector(const char *text, int size, void (*put)(int, const char *, void *),
                       void *into) {
    char item[64];
    int i = 0;
    const char *s = text;
    if (strncmp(s, "#(", 2)) fail("not a vector", text);
    s += 2;
    for (;;) {
        size_t n = 0;
        while (*s == ' ') s++;
        if (*s == ')' || !*s) break;
        while (*s && *s != ' ' && *s != ')') { if (n + 1 < sizeof item) item[n++] = *s; s++; }
        item[n] = 0;
        if (i >= size) fail("a vector longer than the input's", text);
        put(i++, item, into);
    }
    if (i != size) fail("a vector shorter than the input's", text);
}

static inline void put_real_at(int i, const char *t, void *v) {
    ((grl_real *)v)[i] = (grl_real)get_real(t);
}

static inline void put_int_at(int i, const char *t, void *v) { ((int64_t *)v)[i] = get_int(t); }

static inline void put_bool_at(int i, const char *t, void *v) { ((bool *)v)[i] = get_bool(t); }

/* cycle * dt, rounded to 9 decimals as grl run writes the time column */
static void put_time(double t) {
    char text[64];
    snprintf(text, sizeof text, "%.9f", t);
    put_real(strtod(text, NULL));
}
"""


def harness(program: CProgram) -> str:
    """The C source of the harness of `program` (`NAME_harness.c`)."""
    p = program.name
    setters = [_setter(i, f) for i, f in enumerate(program.inputs)]
    names = ", ".join(f'"{f.label}"' for f in program.inputs) or '""'
    header = ",".join(["cycle", "time", *(o.name for o in program.outputs)])
    prints = []
    for k, o in enumerate(program.outputs):
        prints.append('    fputs(",", stdout);')
        prints += _printer(o, f"out.{o.cname}", k)
    return _used(
        "\n".join(
            [
                f"/* {p}_harness.c: generated by grl; replays a grl sim --record CSV on stdin and",
                " * prints the trace grl run --inputs prints. */",
                f'#include "{p}.h"',
                _RUNTIME,
                f"static const char *const input_names[] = {{{names}}};",
                f"static const int n_inputs = {len(program.inputs)};",
                "",
                f"static void set_input(int k, const char *text, {p}_inputs *in) {{",
                "    switch (k) {",
                *setters,
                "    default: (void)text; (void)in; break;",
                "    }",
                "}",
                "",
                "int main(void) {",
                "    static char line[1 << 20], field[1 << 16];",
                "    int column[256];",
                "    int columns = 0, k, rc;",
                "    long cycle = 0;",
                "    double t0 = 0, dt = 0.05;",
                "    const char *at;",
                f"    {p}_state st;",
                f"    {p}_inputs in;",
                f"    {p}_outputs out;",
                f"    {p}_init(&st);",
                f"    {p}_default_inputs(&in);",
                "    memset(&out, 0, sizeof out);",
                '    if (!fgets(line, sizeof line, stdin)) fail("no header", NULL);',
                "    at = line;",
                '    if (!next_field(&at, field, sizeof field) || strcmp(field, "cycle")',
                '        || !next_field(&at, field, sizeof field) || strcmp(field, "time"))',
                '        fail("not a recording: the header must start cycle,time", NULL);',
                "    while (at && next_field(&at, field, sizeof field) && columns < 256) {",
                "        for (k = 0; k < n_inputs && strcmp(input_names[k], field); k++) {}",
                '        if (k == n_inputs) fail("the program has no input", field);',
                "        column[columns++] = k;",
                "    }",
                f'    puts("{header}");',
                "    while (fgets(line, sizeof line, stdin)) {",
                "        double t;",
                "        line_no++;",
                "        at = line;",
                "        next_field(&at, field, sizeof field);",
                "        next_field(&at, field, sizeof field);",
                "        t = get_real(field);",
                "        if (cycle == 0) t0 = t;",
                "        else if (cycle == 1) dt = t - t0;",
                "        for (k = 0; k < columns; k++) {",
                "            if (!next_field(&at, field, sizeof field))",
                '                fail("too few fields", NULL);',
                "            set_input(column[k], field, &in);",
                "        }",
                f"        rc = {p}_step(&st, &in, &out, (double)cycle * dt, dt);",
                "        if (rc) {",
                f"            if (*{p}_error(rc))",
                " " * 16 + f'fprintf(stderr, "error: cycle %ld: %s\\n", cycle, {p}_error(rc));',
                "            else  /* -DGRL_NO_ERROR_TEXTS */",
                '                fprintf(stderr, "error: cycle %ld: error %d\\n", cycle, rc);',
                "            return 1;",
                "        }",
                '        printf("%ld,", cycle);',
                "        put_time((double)cycle * dt);",
                *["    " + x for x in prints],
                '        fputs("\\n", stdout);',
                "        cycle++;",
                "    }",
                "    return 0;",
                "}",
                "",
            ]
        )
    )


def _used(text: str) -> str:
    """`text` without the definitions of the runtime's functions that nothing calls
    (clang's -Wunused-function counts static inline ones too)."""
    chunks = text.split("\n\n")
    while True:
        names = [_defines(c) for c in chunks]
        joined = "\n\n".join(chunks)
        unused = [
            i
            for i, name in enumerate(names)
            if name and len(re.findall(rf"\b{name}\b", joined)) == 1
        ]
        if not unused:
            return joined
        chunks = [c for i, c in enumerate(chunks) if i not in unused]


def _defines(chunk: str) -> str:
    m = re.match(r"(?:/\*.*?\*/\s*)?static (?:inline )?[\w ]+?\**(\w+)\(", chunk.strip(), re.S)
    return m.group(1) if m and m.group(1) != "main" else ""


def _setter(k: int, f: Field) -> str:
    get = {"real": "(grl_real)get_real", "int": "get_int", "bool": "get_bool"}[f.ctype.kind]
    if f.ctype.shape:
        put = {"real": "put_real_at", "int": "put_int_at", "bool": "put_bool_at"}[f.ctype.kind]
        return f"    case {k}: get_vector(text, {f.ctype.n}, {put}, in->{f.name}); break;"
    return f"    case {k}: in->{f.name} = {get}(text); break;"


def _printer(o: Output, target: str, k: int) -> list[str]:
    if o.fields:
        out = [f'    fputs("({o.group}", stdout);']
        for f in o.fields:
            out.append('    fputs(" ", stdout);')
            out += _printer(f, f"{target}.{f.cname}", k)
        return [*out, '    fputs(")", stdout);']
    assert o.ctype is not None
    put = {"real": "put_real", "int": "put_int", "bool": "put_bool"}[o.ctype.kind]
    if not o.ctype.shape:
        return [f"    {put}({target});"]
    return [
        '    fputs("#(", stdout);',
        f"    for (k = 0; k < {o.ctype.n}; k++) {{",
        '        if (k) fputs(" ", stdout);',
        f"        {put}({target}[k]);",
        "    }",
        '    fputs(")", stdout);',
    ]
