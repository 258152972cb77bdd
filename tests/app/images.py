"""Reference-image comparison (matplotlib's RMS comparison, on PNGs of any origin).

Regenerate the stored references with ``make references`` after a deliberate visual change, look at
them, and commit them."""
from pathlib import Path

from matplotlib.testing.compare import compare_images

REFERENCE = Path(__file__).parent / "reference"
TOLERANCE = 4.0          # RMS difference in 0..255 grey levels


def assert_matches(actual, name, tol=TOLERANCE):
    expected = REFERENCE / f"{name}.png"
    assert expected.exists(), f"missing reference image {expected}: run `make references`"
    err = compare_images(str(expected), str(actual), tol, in_decorator=True)
    assert err is None, f"{name} differs from its reference: {err}"
