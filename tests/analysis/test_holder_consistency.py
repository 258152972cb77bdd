"""A Hölder interval whose bounds disagree is never reported (analysis.regularity.holder refuses it with a
message), and the long float mask that used to produce one (DD n = 8, k = 16: 271 coefficients, within
1e-10 in the 2-norm of 68 sum rules) now meets exactly its 32 and is analysed like the built-in scheme
(tests/schemes/test_float_mask_rules.py)."""

import pytest

from subdivstudio import schemes
from subdivstudio.analysis import jsr, regularity


def test_bounds_that_disagree_are_refused_with_a_message(monkeypatch):
    real = jsr.product_bounds

    def low_upper(T, **kw):  # an upper bound below the norms' lower bound, as rounding could make it
        pb = real(T, **kw)
        pb.rho_low = pb.rho_high * 16
        return pb

    monkeypatch.setattr(regularity, "product_bounds", low_upper)
    with pytest.raises(ValueError, match="cannot be computed reliably.*lower .* > upper"):
        regularity.holder(schemes.from_mask("-1, 0, 9, 16, 9, 0, -1", -3), certify=False)


def test_the_same_mask_given_exactly_is_analysed():
    m = schemes.make("DD", n=4, k=2).mask()
    h = regularity.holder(schemes.from_mask(m, m.offset))
    assert h.lower <= h.upper and h.lower == pytest.approx(4.100706337, abs=1e-6)
