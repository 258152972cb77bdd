"""The circle panel: the circle-reproducing non-stationary schemes (exp-4point, and exp-bspline with its
samples prescaled by θ/sin θ) against the κ-scheme and the stationary four-point scheme, on n uniform and
on n uneven samples of the unit circle: the relative radius error and curvature error along the refined
polygon (app.circles_figure, analysis.circles), with the largest errors written under the plot.

The non-stationary schemes' parameter is the sampling angle θ = 2π/n, so they reproduce the circle only
from uniform samples; the κ-scheme from any.  The comparison is computed with the figure, on the panel's
render thread (off the GUI thread), and kept per setting."""

from __future__ import annotations

import functools
from html import escape
from types import SimpleNamespace

from qtpy.QtWidgets import QDoubleSpinBox, QHBoxLayout, QLabel

from .panels import PlotPanel, beside
from .spin import TypedSpinBox


@functools.lru_cache(maxsize=16)
def _comparison(n: int, levels: int, uneven: float, k: int) -> dict:
    from ..circles_figure import comparison

    return comparison(n, levels, uneven, k)


def summary(data: dict) -> str:
    """The largest relative radius and curvature errors of each scheme, per case, as plain text."""
    lines = ["largest |radius error| / |curvature error|:"]
    for case in ("uniform", "uneven"):
        parts = [f"{label} {d['radius']:.1e} / {d['curvature']:.1e}" for (c, label), d in data.items() if c == case]
        lines.append(f"{case}: " + " · ".join(parts))
    return "\n".join(lines)


def summary_html(data: dict) -> str:
    """:func:`summary` as rich text, each scheme's name in its colour in the plots (the panel's legend)."""
    rows = []
    labels = list(dict.fromkeys(label for _, label in data))
    for label in labels:
        from matplotlib.colors import to_hex

        from ..circles_figure import line_color

        color = to_hex(line_color(label))
        cells = "".join(
            f"<td>&nbsp;{data[(case, label)]['radius']:.1e} / {data[(case, label)]['curvature']:.1e}&nbsp;</td>"
            for case in ("uniform", "uneven")
        )
        rows.append(f"<tr><td><b style='color:{color}'>{escape(label)}</b></td>{cells}</tr>")
    head = "<tr><td>largest |radius| / |curvature| error</td><td>&nbsp;uniform</td><td>&nbsp;uneven</td></tr>"
    return f"<table cellspacing='0'>{head}{''.join(rows)}</table>"


class CirclePanel(PlotPanel):
    title = "Circles: non-stationary vs κ"

    def __init__(self, win):
        super().__init__(win)
        self.win = win
        row = QHBoxLayout()
        self.n = TypedSpinBox(minimum=3, maximum=64, value=8, prefix="n = ", what="the samples")
        self.n.setToolTip("samples of the unit circle (θ = 2π/n is the non-stationary schemes' parameter)")
        self.uneven = QDoubleSpinBox(minimum=0.0, maximum=0.45, singleStep=0.05, decimals=2, value=0.3)
        self.uneven.setPrefix("uneven ")
        self.uneven.setToolTip("each uneven sample's angle is moved by up to this fraction of the spacing")
        self.levels = TypedSpinBox(minimum=1, maximum=9, value=6, prefix="levels ", what="the levels")
        self.k = TypedSpinBox(minimum=0, maximum=8, value=2, prefix="κ-scheme k = ", what="k")
        for w in (self.n, self.uneven, self.levels, self.k):
            row.addWidget(w)
            w.valueChanged.connect(lambda _: self.redraw())
        row.addStretch(1)
        self.layout().insertLayout(0, row)
        self.numbers = QLabel()
        self.numbers.setStyleSheet("color: #444; font-size: 9pt")
        beside(self, self.numbers)
        self.rendered.connect(self._say_numbers)
        self.redraw()

    def settings(self) -> tuple:
        return self.n.value(), self.levels.value(), round(self.uneven.value(), 2), self.k.value()

    def redraw(self):
        self.draw(SimpleNamespace(stale=False))  # a new token per setting: the latest one wins

    def snapshot(self):
        return self.settings()

    def build(self, fig, results):
        self.build_from(fig, results, self.snapshot())

    def build_from(self, fig, results, state):
        n, levels, uneven, k = state
        from ..circles_figure import draw_comparison

        draw_comparison(fig, _comparison(n, levels, uneven, k), n, fontsize=6.5, legend=False)

    def data(self) -> dict:
        """The comparison of the current settings (computed if need be)."""
        return _comparison(*self.settings())

    def _say_numbers(self):
        self.numbers.setText(summary_html(self.data()))

    def cancel(self):
        self.runner.cancel()
