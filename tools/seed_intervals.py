#!/usr/bin/python3
"""95 % intervals over seeds, as docs/results/README.md reports them.

    tools/seed_intervals.py A1 A2 A3 [-- B1 B2 B3]

A: one value per seed (say IPO's success, %); prints the mean and its Student-t interval,
mean +- t(0.975, n - 1) s / sqrt(n), s the sample std (dividing by n - 1). With B (say
CoPO's), also B's and the interval of the difference mean(B) - mean(A) by Welch's t
(unequal variances, Welch-Satterthwaite degrees of freedom). Standard library only.
"""
import math
import statistics
import sys


def t_cdf(x, df):
    """P(T <= x) for Student's t with df degrees of freedom (df may be fractional), by
    Simpson's rule on the density from 0 to |x|; ample accuracy for 2 decimals of a
    success rate."""
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    pdf = lambda u: c * (1 + u * u / df) ** (-(df + 1) / 2)
    n, h = 2000, abs(x) / 2000
    area = pdf(0) + pdf(abs(x)) + sum((4 if i % 2 else 2) * pdf(i * h) for i in range(1, n))
    half = area * h / 3
    return 0.5 + half if x >= 0 else 0.5 - half


def t_quantile(p, df):
    lo, hi = 0.0, 1000.0
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if t_cdf(mid, df) < p else (lo, mid)
    return (lo + hi) / 2


def interval(values):
    n = len(values)
    m = statistics.mean(values)
    h = t_quantile(0.975, n - 1) * statistics.stdev(values) / math.sqrt(n)
    return m, m - h, m + h


def welch(a, b):
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    d = statistics.mean(b) - statistics.mean(a)
    h = t_quantile(0.975, df) * math.sqrt(va + vb)
    return d, d - h, d + h, df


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
