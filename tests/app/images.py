"""Reference-image comparison (matplotlib's RMS comparison, on PNGs of any origin).

Regenerate the stored references with ``make references`` after a deliberate visual change, look at
them, and commit them."""

from pathlib import Path

import numpy as np
from matplotlib.testing.compare import compare_images

REFERENCE = Path(__file__).parent / "reference"
TOLERANCE = 4.0  # RMS difference in 0..255 grey levels


def assert_matches(actual, name, tol=TOLERANCE):
    expected = REFERENCE / f"{name}.png"
    assert expected.exists(), f"missing reference image {expected}: run `make references`"
    err = compare_images(str(expected), str(actual), tol, in_decorator=True)
    assert err is None, f"{name} differs from its reference: {err}"


def colormap_pixels(img) -> int:
    """How many pixels of an RGB image have a colour of the viewport's curvature colormaps (the curve:
    sequential, or diverging about zero away from its dark middle)."""
    from matplotlib import colormaps
    from subdivstudio.app.colouring import DIVERGING
    from subdivstudio.app.scene import CMAP

    lut = (
        np.r_[
            colormaps[CMAP](np.linspace(0.3, 1, 64)), DIVERGING(np.r_[np.linspace(0, 0.4, 32), np.linspace(0.6, 1, 32)])
        ][:, :3]
        * 255
    ).astype(int)
    px = np.asarray(img)[..., :3].astype(int).reshape(-1, 3)
    px = px[(px.max(axis=1) - px.min(axis=1)) > 60]  # saturated pixels only
    d = np.min(np.abs(px[:, None, :] - lut[None]).sum(axis=2), axis=1)
    return int((d < 30).sum())
