"""Benchmark of the Scheme layer against the same algorithms in plain Python.

Run: python bench/scheme.py. Prints each workload's time in both and the ratio
(Scheme time / Python time), all measured in this process. Target (DESIGN.md):
(fib 25) at most 15x plain Python.
"""

from __future__ import annotations

import time

from grl.scheme import Interpreter

SCHEME = """
(define (fib n) (if (< n 2) n (+ (fib (- n 1)) (fib (- n 2)))))
(define (count-to n) (let loop ((i 0)) (if (< i n) (loop (+ i 1)) i)))
(define (filter keep? xs)
  (let loop ((xs xs) (acc '()))
    (cond ((null? xs) (reverse acc))
          ((keep? (car xs)) (loop (cdr xs) (cons (car xs) acc)))
          (else (loop (cdr xs) acc)))))
(define (range n) (let loop ((i (- n 1)) (acc '())) (if (< i 0) acc (loop (- i 1) (cons i acc)))))
(define (lists n)
  (let* ((xs (range n))
         (squares (map (lambda (x) (* x x)) xs))
         (evens (filter even? squares))
         (table (map (lambda (x) (cons x (* 2 x))) xs)))
    (list (length evens) (cdr (assoc (- n 1) table)) (cdr (assv (quotient n 2) table)))))
"""


def fib(n: int) -> int:
    return n if n < 2 else fib(n - 1) + fib(n - 2)


def count_to(n: int) -> int:
    i = 0
    while i < n:
        i += 1
    return i


def lists(n: int) -> list:
    xs = list(range(n))
    squares = [x * x for x in xs]
    evens = [x for x in squares if x % 2 == 0]
    table = [(x, 2 * x) for x in xs]
    find = lambda k: next(v for key, v in table if key == k)  # noqa: E731  (assoc)
    return [len(evens), find(n - 1), find(n // 2)]


def best_of(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    interp = Interpreter()
    interp.eval_string(SCHEME, "<bench>")
    workloads = [
        ("(fib 25)", lambda: interp.eval_string("(fib 25)"), lambda: fib(25), 15.0),
        (
            "tail loop 10^6",
            lambda: interp.eval_string("(count-to 1000000)"),
            lambda: count_to(1_000_000),
            None,
        ),
        (
            "map/filter/assoc 10^5",
            lambda: interp.eval_string("(lists 100000)"),
            lambda: lists(100_000),
            None,
        ),
    ]
    assert interp.eval_string("(fib 20)") == fib(20)
    print(f"{'workload':24} {'scheme':>10} {'python':>10} {'ratio':>7}  target")
    for name, scheme, python, target in workloads:
        ts, tp = best_of(scheme), best_of(python)
        goal = f"<= {target:.0f}x" if target else "-"
        print(f"{name:24} {ts * 1e3:8.1f}ms {tp * 1e3:8.1f}ms {ts / tp:6.1f}x  {goal}")


if __name__ == "__main__":
    main()
