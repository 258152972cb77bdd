"""The regularity panel on schemes without a polytope run of their own (issues 12 and 13): the numerical
estimate of S_κ beside the C-scheme's, and Kobbelt's conjecture verdict for E_k; the basis panel
on S_κ: the L-scheme basis it coincides with on collinear data."""

import numpy as np
import pytest

from subdivstudio.analysis.geometric import geometric_exponent
from subdivstudio.app.regularity_notes import GEOMETRIC_LEVEL

pytest.importorskip("pytestqt")
from subdivstudio import schemes  # noqa: E402
from subdivstudio.analysis import kobbelt_conjecture as kc  # noqa: E402
from subdivstudio.analysis.estimate import estimate  # noqa: E402
from subdivstudio.app.regularity_notes import LEVELS  # noqa: E402
from tests.app.window_helpers import settle, win  # noqa: E402,F401


def shown(panel) -> str:
    return panel.method.text().replace("\u200b", "")


def drawn_levels(panel):
    """The horizontal lines of the panel's estimate plot: their y values."""
    ax = panel.figure.axes[0]
    return [ln.get_ydata()[0] for ln in ax.lines if len(set(ln.get_ydata())) == 1]


@pytest.mark.parametrize("k", [2, 3])
def test_kappa_panel_shows_the_estimate_beside_the_c_scheme(win, qtbot, k):
    panel = win.panels["RegularityPanel"]
    if k != 2:  # the default session is κ, k = 2
        win.session.set_scheme("kappa", {"k": k})
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.estimate is not None and panel.estimate.label.endswith(f"k={k}"), timeout=30000)
    ours = estimate(schemes.make("kappa", k=k), levels=LEVELS)  # computed here, independently
    ref = estimate(schemes.make("C", k=k), levels=LEVELS)
    text = shown(panel)
    assert f"κ-scheme k={k}" in text and f"C-scheme k={k}" in text
    assert f"≈ {ours.parametric:.3f} ± {ours.parametric_spread:.3f}" in text
    assert f"C-scheme k={k}: {ref.parametric:.3f} ± {ref.parametric_spread:.3f}" in text
    geo = geometric_exponent(schemes.make("kappa", k=k), last=GEOMETRIC_LEVEL)  # the arc-length exponent
    assert f"geometric exponent (arc length, measured on 4 test polygons): {geo.low:.3f}–{geo.high:.3f}" in text
    assert "estimated parametric exponent" in text
    qtbot.waitUntil(lambda: not win.runner.running("holder"), timeout=20000)  # the estimate's job ends
    assert panel.holder is None  # and no Hölder interval for κ (no symbol)
    qtbot.waitUntil(
        lambda: (
            panel.figure is not None and panel.renders > 0 and np.isclose(drawn_levels(panel), ours.parametric).any()
        ),
        timeout=20000,
    )
    ys = drawn_levels(panel)
    assert np.isclose(ys, ours.parametric).any() and np.isclose(ys, ref.parametric).any()


def test_latest_scheme_wins_and_linear_schemes_drop_the_estimate(win, qtbot):
    panel = win.panels["RegularityPanel"]
    win.session.set_scheme("kappa", {"k": 3})
    win.session.set_scheme("kappa", {"k": 1})  # supersedes k = 3 while it runs
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.estimate is not None, timeout=30000)
    qtbot.wait(500)
    assert panel.estimate.label == "κ-scheme k=1"
    e = estimate(schemes.make("kappa", k=1), levels=LEVELS)
    assert f"≈ {e.parametric:.3f}" in shown(panel)
    win.session.set_scheme("C", {"k": 3})
    qtbot.waitUntil(lambda: panel.holder is not None, timeout=30000)
    assert panel.estimate is None and "κ-scheme" not in shown(panel)
    assert round(panel.holder.upper, 3) == 3.844


@pytest.mark.parametrize(
    "k, verdict, number",
    [
        (4, kc.PROVED_BELOW, "exponent 5.6875"),
        (5, kc.DISPROVED, "log2(1+3^5) = 7.9307 < 8"),
        (3, kc.HOLDS, "exponent 4.0882"),
    ],
)
def test_variational_panel_states_kobbelts_conjecture(win, qtbot, k, verdict, number):
    panel = win.panels["RegularityPanel"]
    win.session.set_scheme("variational", {"order": k})
    settle(qtbot, win)
    qtbot.waitUntil(lambda: panel.kobbelt is not None, timeout=30000)
    text = shown(panel)
    assert f"Kobbelt conjectured C^{2 * k - 2} for E_{k}" in text
    assert verdict in text and number in text
    assert kc.row(k)["verdict"] == verdict  # the analysis says the same
    win.session.set_scheme("variational", {"order": k, "window": 1})  # the finite-window scheme
    settle(qtbot, win)
    qtbot.waitUntil(lambda: "Kobbelt conjectured" not in shown(panel), timeout=30000)
    assert panel.kobbelt is None


def test_kappa_basis_panel_shows_the_l_basis_it_is_on_collinear_data(win, qtbot):
    from subdivstudio.analysis import basis

    settle(qtbot, win)
    panel = win.panels["BasisPanel"]
    qtbot.waitUntil(lambda: not win.results.scheme.pending and panel.figure is not None, timeout=30000)
    L = schemes.make("L", k=2)
    x = np.cumsum(np.random.default_rng(3).uniform(0.5, 2, 11))  # collinear, uneven spacing
    P = np.outer(x, [0.6, 0.8]) + [0.3, -1.0]
    assert np.allclose(
        schemes.make("kappa", k=2).subdivide(P, levels=4, closed=False),
        L.subdivide(P, levels=4, closed=False),
        atol=1e-13,
    )
    u, phi = basis.basis_function(L, levels=8)
    ax = panel.figure.axes[0]
    assert "on collinear data S_κ = S_L: basis of the L-scheme, k=2" in ax.get_title()
    assert f"support width {basis.support_width(L):g}" in ax.get_title()
    assert any(len(ln.get_ydata()) == len(phi) and np.allclose(ln.get_ydata(), phi) for ln in ax.lines)
    assert win.results.scheme.shrinkage is None and not win.results.scheme.linear
