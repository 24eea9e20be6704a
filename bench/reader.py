"""Benchmark of the reader: a large GRL source read with positions.

Run: python bench/reader.py [megabytes]. Generates at least 1 MB (default) of
GRL-like source (define-signal, define-action and define-plan forms with comments,
strings and numbers), reads it with `read_all` (every pair gets its spans), and
prints the rate in MB/s, the best of three runs, by the wall clock and by process
CPU time. Target (DESIGN.md): >= 0.5 MB/s.
"""

from __future__ import annotations

import random
import sys
import time

from grl.reader import read_all

TEMPLATE = """\
;; unit {i}: sensing, one action and a plan that uses it
(define-signal front-{i} (vector-min (vector-region-circular sonar {a} 3)))
(define-signal blocked-{i}? (< front-{i} {b}))  ; mm
(define-signal turn-{i} (behavior blocked-{i}? (rt-vector {c} 0.0)))
#| tuning notes for unit {i}:
   gains were measured on the bench robot |#
(define-action (drive-{i} (target {b}) (speed {d}))
  (initially-running? #f)
  (terminate-when (>= odometer target))
  (rt-vector 0.0 speed))
(define-plan (patrol-{i} (laps {e}))
  (let ((i 0) (name "patrol {i}: \\"go\\""))
    (while (< i laps)
      (drive-{i} (+ odometer {b}))           ; sampled when the call fires
      (sleep {f})
      (set! i (+ i 1)))
    '(done ,i #\\x {g}/3 #(1 2 3))))
"""


def generate(megabytes: float, seed: int = 7) -> str:
    """GRL-like source of at least `megabytes` MB (10**6 characters, ASCII)."""
    rng = random.Random(seed)
    parts: list[str] = []
    size = 0
    i = 0
    while size < megabytes * 1_000_000:
        unit = TEMPLATE.format(
            i=i,
            a=rng.randrange(16),
            b=rng.randrange(100, 5000),
            c=round(rng.uniform(-1, 1), 3),
            d=round(rng.uniform(50, 400), 1),
            e=rng.randrange(1, 9),
            f=rng.randrange(10, 2000),
            g=rng.randrange(1, 100),
        )
        parts.append(unit)
        size += len(unit)
        i += 1
    return "".join(parts)


def main(argv: list[str]) -> None:
    megabytes = float(argv[1]) if len(argv) > 1 else 1.0
    text = generate(megabytes)
    mb = len(text.encode("utf-8")) / 1_000_000
    read_all("(warm up)", "<bench warm-up>")
    best = best_cpu = float("inf")
    count = 0
    for _ in range(3):
        start, start_cpu = time.perf_counter(), time.process_time()
        count = len(read_all(text, "<bench reader>"))
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - start_cpu)
    print(f"reader: {mb:.2f} MB, {count} top-level forms, best of 3: {best:.2f} s")
    print(f"reader: {mb / best:.2f} MB/s with positions (target >= 0.5 MB/s)")
    # On a busy machine the wall clock also counts time spent waiting for a core.
    print(f"reader: {mb / best_cpu:.2f} MB/s of process CPU time")


if __name__ == "__main__":
    main(sys.argv)
