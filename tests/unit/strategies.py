"""Hypothesis strategies shared by the unit tests: control polygons, weights, knot vectors."""
import numpy as np
from hypothesis import strategies as st
from hypothesis import settings
from hypothesis.extra import numpy as hnp


def examples(n, **kwargs):
    """Settings for a property test that runs ``n`` examples in `make test` (slow tests ask for fewer than the
    profile's 60). Under `make fuzz` the fuzz profile's count (2000 by default) applies to every test."""
    fuzz = settings.default.max_examples if not settings.default.derandomize else 0
    return settings(max_examples=max(n, fuzz), **kwargs)


coords = st.floats(-10, 10, allow_nan=False, allow_infinity=False, width=64)
params = st.floats(0, 1, allow_nan=False)


def points(n_min=2, n_max=9, dims=(2, 3)):
    return st.tuples(st.integers(n_min, n_max), st.sampled_from(dims)).flatmap(
        lambda s: hnp.arrays(np.float64, s, elements=coords))


def weights(n):
    return hnp.arrays(np.float64, (n,), elements=st.floats(0.2, 5.0))


@st.composite
def knot_vectors(draw, degree, count, clamped=True):
    """A valid full knot vector on [0, 1] for ``count`` control points, interior multiplicities <= degree.

    Repeated knots are drawn on purpose (each knot may copy its predecessor while that one's
    multiplicity is below the degree).
    """
    interior = count - degree - 1
    raw = sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=interior, max_size=interior)))
    repeat = draw(st.lists(st.booleans(), min_size=interior, max_size=interior))
    for i in range(1, interior):
        if repeat[i]:
            raw[i] = raw[i - 1]
    kept = []
    for x in raw:  # cap every multiplicity at the degree
        if kept.count(x) < degree:
            kept.append(x)
    while len(kept) < interior:  # refill with midpoints of the widest gaps: always new values
        ends = sorted(set(kept) | {0.0, 1.0})
        gaps = np.diff(ends)
        g = int(np.argmax(gaps))
        kept.append(0.5 * (ends[g] + ends[g + 1]))
    raw = np.sort(np.asarray(kept, dtype=float))
    if clamped:
        return np.concatenate([np.zeros(degree + 1), raw, np.ones(degree + 1)])
    lead = -np.arange(degree, 0, -1) * 0.1
    return np.concatenate([lead, [0.0], raw, [1.0], 1 + np.arange(1, degree + 1) * 0.1])
