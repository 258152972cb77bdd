"""A Hölder interval whose bounds disagree is never reported: the long float mask of DD n = 8, k = 16 meets
many more sum rules to 1e-10 than its exact mask has (32), and dividing them out loses the accuracy."""

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import regularity


def test_a_float_mask_whose_bounds_disagree_is_refused_with_a_message():
    m = schemes.make("DD", n=8, k=16).mask()
    with pytest.raises(ValueError, match="cannot be computed reliably.*lower .* > upper"):
        regularity.holder(schemes.from_mask(m.coeffs, m.offset))


def test_the_same_mask_given_exactly_is_analysed():
    m = schemes.make("DD", n=4, k=2).mask()
    h = regularity.holder(schemes.from_mask(m, m.offset))
    assert h.lower <= h.upper and h.lower == pytest.approx(4.100706337, abs=1e-6)
