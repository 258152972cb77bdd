"""Kobbelt's variational schemes: global (minimize E_k = sum |Delta^k p_i|^2, eq. 7, or any implicit beta,
Section 4) and local (the same minimization over a window of 2r+2 old points, Section 7)."""

from __future__ import annotations

import numpy as np

from . import kobbelt, validate
from .base import Scheme
from .glr import periodic_convolve
from .laurent import Laurent


class GlobalScheme(Scheme):
    """An interpolatory scheme whose new points solve the Euler-Lagrange equations (5)/(6).

    Closed polygons: the circulant system (4) solved in the Fourier domain (Section 8), all levels with
    one FFT and one inverse FFT.  Open polygons (Section 6): the energy of the roughness measure alpha over
    the windows inside the polygon, a banded system per level.  Not stationary: the weights depend on n;
    :meth:`symbol` gives the bi-infinite symbol, truncated.
    """

    def __init__(self, name, params, beta, alpha=None):
        super().__init__(name, params)
        self.beta = np.asarray(beta, dtype=float)
        self.alpha = None if alpha is None else np.asarray(alpha)
        self.open_reason = None  # why open polygons are refused (implicit schemes), or None

    def peak_copies_for(self, closed: bool) -> float:
        """Closed: the complex spectrum of the result and its symbol grid (measured 5.5 output sizes)."""
        return 6.5 if closed else self.peak_copies

    def min_points(self, closed: bool) -> int:
        if closed or self.alpha is None:
            return 3
        return max(2, len(self.alpha) - 1)

    def output_count(self, n, levels, closed):
        return n * 2**levels if closed else (n - 1) * 2**levels + 1

    def _subdivide_closed(self, F, levels, tick=None):
        Q = kobbelt.refine_closed_spectral(F, self.beta, levels)  # all levels in one spectral pass
        if tick is not None:
            tick(levels)
        return Q

    def _step_open(self, F, state):
        if self.open_reason:
            raise ValueError(f"{self.label()}: {self.open_reason}")
        if self.alpha is None or np.iscomplexobj(self.alpha):
            raise ValueError(
                f"{self.label()}: open polygons need a real roughness measure alpha "
                "(Theorem 4 gives none for this beta); refine it as a closed polygon"
            )
        return kobbelt.refine_open_energy(F, self.alpha), None

    def factored_symbol(self, tol: float = 1e-14):
        """(m, r): the bi-infinite symbol a(z) = ((1+z)/2)^m r(z), r truncated at ``tol``."""
        return kobbelt.bi_infinite_symbol(self.beta, tol)

    def symbol(self, tol: float = 1e-14) -> Laurent:
        """The bi-infinite symbol 2 beta(-z)/(beta(z) + beta(-z)), coefficients below ``tol`` dropped."""
        m, r = self.factored_symbol(tol)
        return Laurent.half_one_plus_z() ** m * r


class LocalVariationalScheme(Scheme):
    """Kobbelt Section 7: the new point between p_l and p_{l+1} minimizes E_order over the window
    p_{l-r} .. p_{l+1+r}; its weights are the middle row of B^-1 C in (13).  Stationary, with a mask.

    For order >= 2r+2 the minimum is the degree 2r+1 interpolant: the (2r+2)-point Dubuc-Deslauriers
    rule.  Open polygons use the other rows of B^-1 C near the ends (the window shifted inward)."""

    def __init__(self, order: int, window: int):
        super().__init__("variational", {"order": order, "window": window})
        r = window
        if order > 4 * r + 2:
            raise ValueError(
                f"order {order} is too high for window {r}: the window's refined polygon "
                f"has no differences of order above {4 * r + 2} (Kobbelt Section 7)"
            )
        self.r = r
        self.effective_order = min(order, 2 * r + 2)
        alpha = kobbelt.difference_alpha(self.effective_order)
        I = np.eye(2 * r + 2)
        self.rows = kobbelt.refine_open_energy(I, alpha)[1::2]  # (2r+1, 2r+2): B^-1 C

    @property
    def weights(self) -> np.ndarray:
        """Weights of p_{l-r} .. p_{l+1+r} for the new point between p_l and p_{l+1}."""
        return self.rows[self.r].copy()

    def min_points(self, closed):
        return 3 if closed else 2 * self.r + 2

    def output_count(self, n, levels, closed):
        return n * 2**levels if closed else (n - 1) * 2**levels + 1

    def _step_closed(self, F):
        out = np.empty((2 * len(F),) + F.shape[1:])
        out[0::2] = F
        out[1::2] = periodic_convolve(F, self.weights[::-1], -self.r - 1)
        return out

    def _step_open(self, F, state):
        n, w = len(F), 2 * self.r + 2
        out = np.empty((2 * n - 1,) + F.shape[1:])
        out[0::2] = F
        l = np.arange(n - 1)
        start = np.clip(l - self.r, 0, n - w)
        rows = self.rows[l - start]  # (n-1, w): the window row of each new point
        odd = out[1::2]
        odd[...] = 0.0
        for j in range(w):  # one window column at a time: O(n) temporaries
            odd += rows[:, j, None] * F[start + j]
        return out, None

    def symbol(self) -> Laurent:
        """a(z) = 1 + sum_t w_t z^(2(r-t)+1)."""
        w = self.weights
        c = np.zeros(4 * self.r + 3)
        c[2 * self.r + 1] = 1.0
        for t, wt in enumerate(w):
            c[2 * (self.r - t) + 1 + 2 * self.r + 1] += wt
        return Laurent(c, -(2 * self.r + 1))


def make_variational(order: int = 2, window=None) -> Scheme:
    order = validate.pos_int(order, "order")
    if window is not None:
        return LocalVariationalScheme(order, validate.nonneg_int(window, "window"))
    alpha = kobbelt.difference_alpha(order)
    return GlobalScheme("variational", {"order": order}, kobbelt.beta_from_alpha(alpha), alpha)
