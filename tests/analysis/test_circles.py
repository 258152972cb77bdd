"""Circle reproduction compared (analysis.circles): the non-stationary four-point scheme keeps uniform
samples of a circle on it, the κ-scheme keeps any samples on it, the stationary four-point scheme neither."""

import numpy as np

from subdivstudio import schemes
from subdivstudio.analysis.circles import circle_errors, circle_samples


def test_uniform_and_uneven_circle_samples():
    P, _ = circle_samples(8)
    Pu, t = circle_samples(8, uneven=0.3)
    assert np.allclose(np.linalg.norm(Pu, axis=1), 1) and not np.allclose(np.diff(t), 2 * np.pi / 8)
    ns, kappa, dd = schemes.make("exp-4point", n=8), schemes.make("kappa", k=2), schemes.make("DD", n=2, k=0)
    e = circle_errors(ns, P, levels=6)
    assert e["radius"] < 1e-12 and e["curvature"] < 1e-10
    assert circle_errors(kappa, P)["radius"] < 1e-12 and circle_errors(kappa, Pu)["radius"] < 1e-12
    assert circle_errors(ns, Pu)["radius"] > 1e-3  # uneven samples: not a circle any more
    assert circle_errors(dd, P)["radius"] > 1e-3
    big = circle_errors(ns, 3.0 * P, radius=3.0)
    assert big["radius"] < 1e-12 and len(big["Q"]) == 8 * 2**6
