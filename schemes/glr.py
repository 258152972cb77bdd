"""Generalized Lane-Riesenfeld schemes ``T = S^k Z(., S .)`` (Cashman, Hormann, Reif; eq. 4):
L-schemes (S_L, eq. 3), C-schemes (S_C, eq. 5), Dubuc-Deslauriers 2n-point smoothing (Section 6) and the
circle-preserving kappa-schemes (S_kappa, Section 5)."""

from __future__ import annotations

import math
import sys
from fractions import Fraction

import numpy as np

from . import driver, validate
from .base import Scheme
from .laurent import Laurent
from .smoothers import KappaSmoother, make_linear_smoother


#: closed outputs of fewer rows are refined by the numpy forms unless the kernels are loaded in this process
#: already: importing numba and loading the kernels costs more than the numpy forms take for them
KERNEL_MIN_ROWS = 1 << 16
_use_kernels = True


def use_kernels(flag: bool) -> None:
    """Whether closed polygons may use the compiled kernels (:mod:`schemes.kernels`) in this process.  The
    studio turns them off until it has loaded them from the cache, so that no request imports numba or
    compiles beside its renders (docs/kernels.md); the engine's own default is on."""
    global _use_kernels
    _use_kernels = bool(flag)


def _kernels(F, levels: int):
    """The :mod:`schemes.kernels` module if this request is to try the kernels, else None (numpy forms):
    kernels on (:func:`use_kernels`), at least one level, and the module already loaded or an output of
    ``KERNEL_MIN_ROWS`` rows or more."""
    if not _use_kernels or not levels:
        return None
    mod = sys.modules.get(f"{__package__}.kernels")
    if mod is None and len(F) << levels >= KERNEL_MIN_ROWS and _may_import_kernels():
        from . import kernels as mod
    return mod


#: toolkits beside which numba is neither imported nor compiled off the main thread (docs/kernels.md)
_GUI_MODULES = ("vtkmodules", "vtk", "PyQt5", "PyQt6", "PySide2", "PySide6", "matplotlib.backends")


def _may_import_kernels() -> bool:
    """The main thread, or a process that has loaded no GUI/OpenGL toolkit: numba's first import happens
    nowhere else (as :func:`schemes.jit.may_compile_here` for compiles)."""
    import threading

    return threading.current_thread() is threading.main_thread() or not any(
        name in sys.modules for name in _GUI_MODULES
    )


def periodic_convolve(f: np.ndarray, w: np.ndarray, r0: int) -> np.ndarray:
    """out[q] = sum_t w[t] f[(q - r0 - t) mod n] for every column of f."""
    n, L = len(f), len(w)
    idx = (np.arange(n + L - 1) - r0 - (L - 1)) % n
    g = f[idx]
    out = np.empty_like(f)
    for c in range(f.shape[1]):
        out[:, c] = np.convolve(g[:, c], w, "valid")
    return out


class PolyphaseClosed:
    """Closed polygons of a linear binary scheme given by its even and odd phase masks
    ``self._even``/``self._odd`` = (w_e, r_e): ``(T f)_{2q+e} = sum_t w_e[t] f_{q - r_e - t}``."""

    def _step_closed(self, F):
        return self.numpy_step_closed(F)

    def _subdivide_closed(self, F, levels, tick=None):
        """All levels at once by the fused polyphase kernel (:mod:`schemes.fused`) when it is available,
        else level by level in numpy."""
        kernels = _kernels(F, levels)
        Q = None if kernels is None else kernels.linear_subdivide_closed(F, self._even, self._odd, levels, tick)
        return super()._subdivide_closed(F, levels, tick) if Q is None else Q

    def _direct_closed(self, F, levels, tick=None):
        """The fused kernel straight on F when no level can over- or underflow: each level's points are
        bounded by max|F| times the phases' largest absolute weight sum to the power of the level, and a
        linear step commutes exactly with the power-of-two scaling the generic path would apply, so the
        result is the generic path's to the bit, without its two passes over the output."""
        big = float(np.abs(F).max())
        gain = max(float(np.abs(self._even[0]).sum()), float(np.abs(self._odd[0]).sum()), 1.0)
        if not (1e-280 < big and math.log10(big) + levels * math.log10(gain) < 280):
            return None
        kernels = _kernels(F, levels)
        return None if kernels is None else kernels.linear_subdivide_closed(F, self._even, self._odd, levels, tick)

    def numpy_step_closed(self, F):
        out = np.empty((2 * len(F),) + F.shape[1:])
        out[0::2] = periodic_convolve(F, *self._even)
        out[1::2] = periodic_convolve(F, *self._odd)
        return out


class LRScheme(Scheme):
    """A generalized Lane-Riesenfeld scheme with smoothing operator S and k smoothing stages."""

    def __init__(self, name: str, params: dict, smoother, k: int):
        super().__init__(name, params)
        self.S = smoother
        self.k = validate.nonneg_int(k, "k")
        self.linear = smoother.linear

    def min_points(self, closed: bool) -> int:
        return self.S.min_points(closed)

    def output_count(self, n: int, levels: int, closed: bool) -> int:
        return n * 2**levels if closed else driver.open_count(n, self.k, levels)

    def _step_open(self, F, state):
        return driver.step_open(self.S, self.k, F, bool(state))

    def limit_shift(self) -> float:
        """Where index 0 sits in the limit, in coarse units.  Each step maps ``u_i -> u_0 + i/2 + k/4``
        (Section 1: T Z = Z/2 for even k and Z/2 + 1/4 for odd k), so the shifts add up to k/2."""
        return self.k / 2.0


class LinearLRScheme(PolyphaseClosed, LRScheme):
    """L-, C- and DD-schemes: linear, with a mask and a symbol.

    Closed polygons are refined by the two polyphase filters of the step's mask (one pass per level
    instead of k+1); :meth:`reference_step` is the literal operator-by-operator form of eq. 4.
    """

    def __init__(self, name, params, smoother, k):
        super().__init__(name, params, smoother, k)
        tau = self.response()
        p = tau.powers
        self._even = (tau.coeffs[p % 2 == 0], int(p[p % 2 == 0][0]) // 2)
        self._odd = (tau.coeffs[p % 2 != 0], (int(p[p % 2 != 0][0]) - 1) // 2)

    def smoothing_mask(self):
        """(mask, offset): ``(S f)_i = sum_j mask[j] f_{i + offset + j}``."""
        return self.S.mask.copy(), self.S.offset

    def smoothing_symbol(self) -> Laurent:
        return self.S.symbol()

    def symbol(self) -> Laurent:
        """t(z) = s(z)^k (1 + s(z^2)/z), the symbol of one step (Section 6; for S_C Theorem 7's proof:
        t = ((1+z)/2)^(k+4) p(z)^k q(z) up to a power of z)."""
        s = self.S.symbol()
        return s**self.k * (1 + s.subs_power(2) * Laurent.monomial(-1))

    def exact_factored_symbol(self):
        """(m, r) with t(z) = ((1+z)/2)^m r(z), m maximal, factored in exact rational arithmetic
        (floating-point division by (1+z) loses factors of long masks); r as a float Laurent."""
        m, q, offset = self.exact_factored_coefficients()
        return m, Laurent([float(x) for x in q], offset)

    def exact_symbol(self) -> tuple[list, int]:
        """(c, offset): t(z) = z^offset sum_i c_i z^i with c exact Fractions (the smoothing mask's
        exact coefficients through eq. 4)."""
        from .laurent import exact_convolve, exact_power

        s = list(self.S.exact_mask)  # powers 1-w .. w
        s2 = [0] * (2 * len(s) - 1)
        s2[::2] = s  # s(z^2): powers 2-2w .. 2w
        lo2 = 2 * (1 - self.S.w) - 1  # s(z^2)/z
        one_lo, one_hi = min(0, lo2), max(0, lo2 + len(s2) - 1)
        ref = [0] * (one_hi - one_lo + 1)
        ref[-one_lo] += 1
        for i, x in enumerate(s2):
            ref[lo2 - one_lo + i] += x
        c = [Fraction(x) for x in exact_convolve(exact_power(s, self.k), ref)]
        offset = self.k * (1 - self.S.w) + one_lo
        nz = [i for i, x in enumerate(c) if x]
        return c[nz[0] : nz[-1] + 1], offset + nz[0]

    def exact_response(self) -> tuple[list, int]:
        """(c, offset) of :meth:`response` in exact Fractions (the exact mask of one step)."""
        c, offset = self.exact_symbol()
        return c, offset - self.k

    def exact_factored_coefficients(self):
        """(m, q, offset): t(z) = ((1+z)/2)^m z^offset sum_i q_i z^i with q exact Fractions."""
        from .laurent import exact_factor_one_plus_z

        c, offset = self.exact_symbol()
        m, q = exact_factor_one_plus_z(c)
        return m, q, offset

    def response(self) -> Laurent:
        """T applied to the Kronecker delta in this package's indexing: ``z^-k t(z)``.

        ``(T f)_i = sum_p tau_{i - 2p} f_p``."""
        return self.symbol() * Laurent.monomial(-self.k)

    def reference_step(self, P, closed=True):
        F = self.check(P, closed)
        if closed:
            return driver.step_closed(self.S, self.k, F)
        return driver.step_open(self.S, self.k, F)[0]


class KappaScheme(LRScheme):
    """kappa-schemes: planar and non-linear.  3-D input must be planar; it is refined in its plane."""

    dims = (2, 3)

    def _step_closed(self, F):
        return driver.step_closed(self.S, self.k, F)

    def _subdivide_closed(self, F, levels, tick=None):
        kernels = _kernels(F, levels)
        Q = None if kernels is None else kernels.kappa_subdivide_closed(F, self.k, levels, tick)
        return super()._subdivide_closed(F, levels, tick) if Q is None else Q

    def _direct_closed(self, F, levels, tick=None):
        """Planar closed polygons straight through the kernel, which scales by a power of two inside and
        checks the result's finiteness as it writes it (:func:`schemes.kernels.kappa_subdivide_closed`)."""
        kernels = _kernels(F, levels)
        if F.shape[1] != 2 or kernels is None:
            return None
        validate.no_coincident(validate.normalise(F)[0], True, self.label())  # edge lengths of tiny F underflow
        return kernels.kappa_subdivide_closed(F, self.k, levels, tick)

    def _begin(self, F, closed):
        validate.no_coincident(F, closed, self.label())
        if F.shape[1] == 2:
            return F, None
        c = F.mean(axis=0)
        X = F - c
        if not np.all(np.isfinite(X)):  # never hand NaN to the SVD (LAPACK may not return)
            raise ValueError(f"{self.label()}: the points' plane cannot be computed (non-finite sums)")
        _, sv, Vt = np.linalg.svd(X, full_matrices=False)
        scale = max(sv[0], np.finfo(float).tiny)
        if sv[2] > 1e-9 * scale:
            raise ValueError(
                f"{self.label()} needs planar points; these are {sv[2] / scale:.2g} "
                "out of their best-fit plane (relative to their extent)"
            )
        basis = Vt[:2]
        return X @ basis.T, (c, basis)

    def _end(self, Q, ctx):
        if ctx is None:
            return Q
        c, basis = ctx
        return Q @ basis + c


def make_lr(family: str, k: int = 0, n: int = 2):
    k = validate.nonneg_int(k, "k")
    if family == "kappa":
        return KappaScheme("kappa", {"k": k}, KappaSmoother(), k)
    if family == "DD":
        n = validate.pos_int(n, "n")
        return LinearLRScheme("DD", {"n": n, "k": k}, make_linear_smoother("DD", n), k)
    return LinearLRScheme(family, {"k": k}, make_linear_smoother(family), k)
