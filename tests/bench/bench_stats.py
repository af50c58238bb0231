"""Statistics the bench scripts share (regret_suite.py, takeno_reference.py)."""
import math


def mean_se(values):
    """Mean and standard error of the mean; the error is nan for fewer than two values."""
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, float('nan')
    var = sum((v - m) ** 2 for v in values) / (len(values) - 1)
    return m, math.sqrt(var / len(values))
