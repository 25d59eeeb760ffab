"""check_domain: parameters inside the domain pass through without a copy (issue 14: peak memory of a
scattered evaluation stays below twice its output), parameters within the slack are clamped, further out refused."""
import numpy as np
import pytest

from cagd_wb.core.bezier import DOMAIN_SLACK, check_domain
from cagd_wb.errors import DomainError


def test_inside_domain_is_not_copied():
    t = np.linspace(0.0, 1.0, 101)
    out = check_domain(t, 0.0, 1.0)
    assert np.shares_memory(out, t)
    assert np.array_equal(out, t)


def test_slack_is_clamped_without_touching_the_input():
    t = np.array([0.5, 1.0 + DOMAIN_SLACK / 2, -DOMAIN_SLACK / 2])
    kept = t.copy()
    out = check_domain(t, 0.0, 1.0)
    assert out.tolist() == [0.5, 1.0, 0.0]
    assert np.array_equal(t, kept)


@pytest.mark.parametrize("bad", [1.0 + 4 * DOMAIN_SLACK, np.nan, np.inf])
def test_outside_or_not_finite_is_refused(bad):
    with pytest.raises(DomainError, match="t"):
        check_domain(np.array([0.5, bad]), 0.0, 1.0)


def test_scalar_and_empty():
    assert check_domain(0.25, 0.0, 1.0) == 0.25
    assert check_domain(np.array([]), 0.0, 1.0).size == 0
