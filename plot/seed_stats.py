"""Means and 95 % intervals over seeds (docs/spec.md 3.2): Student's t for one group, Welch's
t for the difference of two. Standard library only; used by copo_plot.py's report and by
tools/seed_intervals.py."""
import math
import statistics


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
    """mean(b) - mean(a) with its Welch 95 % interval and degrees of freedom."""
    return welch_from_moments(statistics.mean(a), statistics.variance(a), len(a),
                              statistics.mean(b), statistics.variance(b), len(b))


def welch_from_moments(mean_a, var_a, n_a, mean_b, var_b, n_b):
    """welch() from each group's mean, sample variance (divided by n - 1) and size: for a
    published group known only by its mean and std."""
    va, vb = var_a / n_a, var_b / n_b
    if va + vb == 0:  # every seed alike on both sides: no spread to widen the interval
        d = mean_b - mean_a
        return d, d, d, math.inf
    df = (va + vb) ** 2 / (va ** 2 / (n_a - 1) + vb ** 2 / (n_b - 1))
    d = mean_b - mean_a
    h = t_quantile(0.975, df) * math.sqrt(va + vb)
    return d, d - h, d + h, df
