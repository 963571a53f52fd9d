#!/usr/bin/python3
"""95 % intervals over seeds, as docs/results/README.md reports them.

    tools/seed_intervals.py A1 A2 A3 [-- B1 B2 B3]

A: one value per seed (say IPO's success, %); prints the mean and its Student-t interval,
mean +- t(0.975, n - 1) s / sqrt(n), s the sample std (dividing by n - 1). With B (say
CoPO's), also B's and the interval of the difference mean(B) - mean(A) by Welch's t
(unequal variances, Welch-Satterthwaite degrees of freedom). Standard library only.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from seed_stats import interval, welch  # noqa: E402


def main(argv):
    try:
        if "--" in argv:
            k = argv.index("--")
            a, b = [float(v) for v in argv[:k]], [float(v) for v in argv[k + 1:]]
        else:
            a, b = [float(v) for v in argv], []
    except ValueError as e:
        sys.exit(f"seed_intervals: error: {e}")
    if len(a) < 2 or (b and len(b) < 2) or ("--" in argv and not b):
        sys.exit("seed_intervals: error: give at least 2 values per group "
                 "(A1 A2 ... [-- B1 B2 ...])")
    print("A: mean %.1f, 95 %% interval [%.1f, %.1f] over %d seeds" % (*interval(a), len(a)))
    if b:
        print("B: mean %.1f, 95 %% interval [%.1f, %.1f] over %d seeds" % (*interval(b), len(b)))
        d, lo, hi, df = welch(a, b)
        print("B - A: %+.1f, 95 %% interval [%+.1f, %+.1f] (Welch, %.1f degrees of freedom)"
              % (d, lo, hi, df))


if __name__ == "__main__":
    main(sys.argv[1:])
