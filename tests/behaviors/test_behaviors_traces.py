"""SPEC §8.1 through `grl run --trace`: every operator case of
test_behaviors_operators.py in one program whose inputs are a schedule indexed by
`cycle`, so each cycle is one row of the table (the inputs a1, a2, a3 of that row)."""

from test_behaviors_operators import CASES

EXPRS = sorted({expr for expr, _, _ in CASES})
ROWS = sorted({inputs for _, inputs, _ in CASES}, key=repr)


def scheme(x) -> str:
    return ("#t" if x else "#f") if type(x) is bool else repr(float(x))


def test_every_operator_case_in_one_trace(grl_cli, tmp_path):
    columns = list(zip(*ROWS))
    lines = [
        f"(define-signal {name} (vector-ref #({' '.join(scheme(x) for x in col)}) cycle))"
        for name, col in zip(("a1", "a2", "a3"), columns)
    ]
    lines += [
        "(define-signal b1 (behavior a1 (rt-vector 1 10)))",
        "(define-signal b2 (behavior a2 (rt-vector 2 20)))",
        "(define-signal b3 (behavior a3 (rt-vector 3 30)))",
    ]
    lines += [f"(define-signal r{k} {expr})" for k, expr in enumerate(EXPRS)]
    program = tmp_path / "operators.grl"
    program.write_text("\n" + "\n".join(lines) + "\n")
    names = [f"r{k}" for k in range(len(EXPRS))]
    ran = grl_cli("run", str(program), "--cycles", str(len(ROWS)), "--trace", ",".join(names))
    assert ran.returncode == 0, ran.stderr
    out = ran.stdout.splitlines()
    assert out[0] == "cycle,time," + ",".join(names)
    trace = [line.split(",") for line in out[1:]]
    assert len(trace) == len(ROWS)
    for expr, inputs, expected in CASES:
        cycle = ROWS.index(inputs)
        got = trace[cycle][2 + EXPRS.index(expr)]
        assert got == expected, f"{expr} with {inputs} (cycle {cycle})"
