"""
Triangular fuzzy sets: the membership functions of judgement nodes and of the Fuzzy-RL rules.

A set is a triangle (a, b, c) with a <= b <= c and its peak at b. A degenerate side is a
shoulder: a == b makes the set 1 everywhere left of b, b == c makes it 1 everywhere right of b.
"""


def membership(a, b, c, x):
    """Return the membership degree of x in the set (a, b, c), in [0, 1]."""
    if x < b:
        if a == b:
            return 1.0
        return 0.0 if x <= a else (x - a) / (b - a)
    if x > b:
        if b == c:
            return 1.0
        return 0.0 if x >= c else (c - x) / (c - b)
    return 1.0


def memberships(sets, x):
    """Return the membership degrees of x in each set of a sequence of (a, b, c)."""
    return [membership(a, b, c, x) for a, b, c in sets]
