"""The statistics of the tables (issue 14), in the standard library only (Debian has no scipy
in the project's package list): the paired t-test over (training seed, task) success rates and
McNemar's exact test over paired evaluation episodes, both two-sided."""
import math


def _betacf(a, b, x):
    """Continued fraction of the regularized incomplete beta (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def incomplete_beta(a, b, x):
    """I_x(a, b), the regularized incomplete beta function."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) +
                     a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def student_t_two_sided_p(t, dof):
    """P(|T| >= |t|) for Student's t with dof degrees of freedom."""
    if math.isinf(t):
        return 0.0
    return incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t))


def paired_t_test(a, b):
    """Two-sided paired t-test of a against b: {"t", "p", "pairs", "mean_difference"}.
    With every difference equal, t is +-inf (p 0) or, when they are all 0, t 0 and p 1."""
    if len(a) != len(b) or len(a) < 2:
        raise ValueError("a paired t-test needs two equally long lists of at least 2 values")
    diffs = [x - y for x, y in zip(a, b)]
    n = len(diffs)
    mean = sum(diffs) / n
    var = sum((d - mean) ** 2 for d in diffs) / (n - 1)
    if var == 0.0:
        t = 0.0 if mean == 0.0 else math.copysign(math.inf, mean)
    else:
        t = mean / math.sqrt(var / n)
    return {"t": t, "p": 1.0 if t == 0.0 else student_t_two_sided_p(t, n - 1), "pairs": n,
            "mean_difference": mean}


def binomial_two_sided_p(b, c):
    """The exact two-sided binomial p of b successes against c under p = 1/2 (1 when b + c = 0)."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(min(b, c) + 1)) / 2.0 ** n
    return min(1.0, 2.0 * tail)


def mcnemar_exact(pairs):
    """McNemar's exact test over paired binary outcomes [(a_success, b_success), ...]:
    {"b": a only, "c": b only, "p"} with the two-sided binomial p of the discordant pairs."""
    b = sum(1 for x, y in pairs if x and not y)
    c = sum(1 for x, y in pairs if y and not x)
    return {"b": b, "c": c, "p": binomial_two_sided_p(b, c), "pairs": len(pairs)}


def sign_test(a, b):
    """The sign test of paired values a against b (e.g. per-seed success of two rows):
    {"wins": a > b, "losses": a < b, "ties", "p"}; ties are left out of the binomial."""
    if len(a) != len(b):
        raise ValueError("a sign test needs two equally long lists")
    wins = sum(1 for x, y in zip(a, b) if x > y)
    losses = sum(1 for x, y in zip(a, b) if x < y)
    return {"wins": wins, "losses": losses, "ties": len(a) - wins - losses,
            "p": binomial_two_sided_p(wins, losses)}
