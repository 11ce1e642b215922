"""What the stage-2 analysis scripts share: a task's family and a Pearson correlation."""
import math


def family(task):
    """The benchmark family of a task name: reach, push or pick_place."""
    for name in ("reach", "push"):
        if task.startswith(name):
            return name
    return "pick_place"


def pearson(x, y):
    """Pearson correlation of two equally long sequences; None when either is constant."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else None
