"""Hölder regularity of linear schemes (generalized LR paper, Sections 3.3 and 4.3; Table 1).

With t(z) = ((1+z)/2)^m r(z) and m maximal, r is the symbol of the scheme on m-th divided differences;
its two matrices T_e = (r_{2i-j+e}) give the Hölder exponent m - log2 JSR{T_0, T_1}.  Reported:

- ``one_step``: m - log2 ||r|| (Section 3.3), and for the C-schemes Theorem 7's k + 4 - log2(3 (3/2)^k + 1);
- ``rioul``: m - (1/L) log2 ||r^[L]||, r^[L](z) = r(z) r(z^2) ... r(z^(2^(L-1)));
- ``upper``: ``m - log2 max rho(P)^(1/|P|)`` over products P of length <= max_len;
- an invariant-polytope certificate that the best product is spectrum-maximizing (then lower = upper),
  or else the polytope-norm bound.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import log2

import numpy as np

from .jsr import invariant_polytope, product_bounds
from .linear import factored_symbol, is_global, require_linear
from .progress import check


#: the words for a Hölder interval's standing, the same in the CLI, JSON, the studio and the docs
VERIFIED = "verified in exact arithmetic"
CERTIFIED = "certified numerically (LP tolerance 1e-10)"
BOUNDS = "bounds (not certified)"


@dataclass
class Holder:
    """A Hölder regularity interval of a linear scheme, as :func:`holder` returns it.

    Attributes
    ----------
    lower, upper : float
        The interval; equal when ``exact``.
    m : int
        Number of factors (1+z)/2 of the symbol.
    method : str
        How the bounds were obtained, in words.
    exact : bool
        True when an invariant polytope proves the best product spectrum-maximizing (lower = upper).
    one_step : float
        ``m - log2 ||r||`` (Section 3.3).
    rioul, rioul_L : float, int
        Rioul's bound ``m - (1/L) log2 ||r^[L]||`` and its L.
    theorem7 : float or None
        Theorem 7's lower bound for the C-schemes.
    smp : tuple
        The spectrum-maximizing product found (a word in 0 and 1).
    notes : list of str
        What the caller should know (a truncated global scheme, the polytope's outcome).
    """

    lower: float
    upper: float
    m: int
    method: str
    certified: bool  # lower = upper: the float invariant polytope closed (LP tolerance 1e-10)
    one_step: float
    rioul: float
    rioul_L: int
    theorem7: float | None = None
    smp: tuple = ()
    notes: list = field(default_factory=list)
    verified: bool = False  # proved in exact arithmetic (r(z) an exact constant); see analysis.certificates

    @property
    def width(self) -> float:
        return self.upper - self.lower

    @property
    def exact(self) -> bool:
        """The same as ``certified`` (the older name; the interval is exact only when ``verified``)."""
        return self.certified

    @property
    def label(self) -> str:
        """:data:`VERIFIED`, :data:`CERTIFIED` or :data:`BOUNDS`."""
        return VERIFIED if self.verified else CERTIFIED if self.certified else BOUNDS

    @property
    def continuity(self) -> int:
        """Integer continuity class C^n guaranteed by the lower bound (n = ceil(lower) - 1)."""
        return int(np.ceil(self.lower - 1e-9)) - 1

    def as_dict(self) -> dict:
        return {
            "lower": self.lower,
            "upper": self.upper,
            "m": self.m,
            "method": self.method,
            "certified": self.certified,
            "verified": self.verified,
            "certificate": self.label,
            "one_step": self.one_step,
            "rioul": self.rioul,
            "rioul_L": self.rioul_L,
            "theorem7": self.theorem7,
            "smp": list(self.smp),
            "continuity": self.continuity,
            "notes": list(self.notes),
        }


def difference_matrices(r) -> list:
    """The difference-scheme matrices ``T_e[i, j] = r_{2i - j + e}``, i, j = 0 .. N-1, e = 0, 1.

    Parameters
    ----------
    r : Laurent
        The factored symbol, with support [0, N] (Daubechies and Lagarias).

    Returns
    -------
    list of two ndarray, shape (N, N)
    """
    c = np.real(np.asarray(r.coeffs, dtype=complex)) if np.iscomplexobj(r.coeffs) else r.coeffs
    N = max(len(c) - 1, 1)
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    out = []
    for e in (0, 1):
        idx = 2 * i - j + e
        ok = (idx >= 0) & (idx < len(c))
        out.append(np.where(ok, c[np.clip(idx, 0, len(c) - 1)], 0.0))
    return out


#: largest difference matrices (N x N) the regularity analysis builds, and the longest symbol it factors
#: in exact rational arithmetic (docs/limits.md)
MAX_MATRIX = 256
MAX_SYMBOL = 512


def check_matrix_size(N: int, max_len: int, s, what: str = "difference matrices", cap: int = MAX_MATRIX):
    """Refuse before any work when the products of length <= max_len of two N x N matrices would not fit
    the memory budget, or N is over the cap (the polytope's LPs, or the exact factoring, take hours)."""
    from subdivstudio.schemes import memory_budget

    need = 2 ** (max_len + 1) * N * N * 8
    if N > cap or need > memory_budget():
        size = (
            f"{N} x {N} {what} (about {need / 2**20:.0f} MiB for products up to length {max_len})"
            if max_len
            else f"{N + 1} {what}"
        )
        raise ValueError(
            f"Hölder regularity of {s!r} needs {size}; the limit is {cap} within the memory budget (see docs/limits.md)"
        )


def theorem7_bound(k: int) -> float:
    """Theorem 7's lower bound ``k + 4 - log2(3 (3/2)^k + 1)`` for the C-scheme with k stages.

    Parameters
    ----------
    k : int
        Number of smoothing stages.

    Returns
    -------
    float
    """
    return k + 4 - log2(3 * 1.5**k + 1)


def fft_convolve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The full linear convolution of two real sequences through real FFTs of a fast length: what
    ``scipy.signal.fftconvolve(a, b)`` computes, by the same transforms, without importing scipy.signal."""
    from scipy import fft

    n = len(a) + len(b) - 1
    size = fft.next_fast_len(n, True)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is inf: the callers check finiteness
        return fft.irfft(fft.rfft(a, size) * fft.rfft(b, size), size)[:n]


def iterated_norm(r, L: int, cancel=None) -> float:
    """``||r^[L]|| = max over residues j mod 2^L of sum_i |r^[L]_{j + 2^L i}|``."""
    prod = np.asarray(r.coeffs, dtype=float)
    for l in range(1, L):
        up = np.zeros((len(r.coeffs) - 1) * 2**l + 1)
        up[:: 2**l] = r.coeffs
        prod = fft_convolve(prod, up) if len(prod) * len(up) > 1e6 else np.convolve(prod, up)
        check(cancel, "Rioul bound")
    q = 2**L
    pad = (-len(prod)) % q
    a = np.abs(np.concatenate([prod, np.zeros(pad)])).reshape(-1, q)
    return float(a.sum(axis=0).max())


def holder(
    s, max_len: int = 8, rioul_L: int = 12, certify: bool = True, tol: float = 1e-12, progress=None, cancel=None
) -> Holder:
    """Hölder regularity interval of a linear scheme (generalized LR paper, Sections 3.3 and 4.3; Table 1).

    The symbol is factored as ``t(z) = ((1+z)/2)^m r(z)`` with m maximal; the two difference matrices of r
    give the exponent ``m - log2 JSR{T_0, T_1}``. The upper bound comes from spectral radii of products of
    length <= ``max_len``, the lower bound from norms (one step, Rioul) and, with ``certify``, an invariant
    polytope that proves the best product spectrum-maximizing (then lower = upper). Kobbelt's global schemes
    are analysed on their symbol truncated at ``tol`` (said in ``notes``).

    Parameters
    ----------
    s : Scheme
        A linear scheme.
    max_len : int, default 8
        Longest product of difference matrices searched.
    rioul_L : int, default 12
        L of Rioul's bound.
    certify : bool, default True
        Try the invariant-polytope certificate.
    tol : float, default 1e-12
        Truncation of a global scheme's symbol.
    progress : callable, optional
        ``progress(fraction, message)``, called as the work proceeds.
    cancel : callable, optional
        ``cancel()`` returning True stops the work with :class:`subdivstudio.analysis.progress.Cancelled`.

    Returns
    -------
    Holder
        For example ``holder(make("C", k=1))`` gives lower = upper = 2.625118607 (Table 1: 2.622, 2.625).

    Raises
    ------
    ValueError
        For a non-linear scheme, or difference matrices over the cap or the memory budget
        (docs/limits.md).
    """
    require_linear(s, "Hölder regularity")
    if not is_global(s):
        check_matrix_size(len(s.symbol()) - 1, 0, s, "symbol coefficients", MAX_SYMBOL)
    m, r = factored_symbol(s, tol=tol if is_global(s) else 1e-10)
    notes = list(getattr(s, "analysis_notes", []))
    if is_global(s):
        notes.append(
            f"global scheme: its mask is infinite; r(z) truncated at {tol:g} ({len(r)} "
            "coefficients), so the bounds are numerical estimates for the true scheme"
        )
    one = m - log2(r.rioul_norm())
    t7 = theorem7_bound(s.k) if s.name == "C" or (s.name == "DD" and s.params.get("n") == 2) else None
    riou = m - log2(iterated_norm(r, rioul_L, cancel)) / rioul_L
    if len(r) == 1:
        val = m - log2(abs(r.coeffs[0]))
        exact_r = not is_global(s) and hasattr(s, "exact_factored_coefficients")
        return Holder(
            val,
            val,
            m,
            f"{VERIFIED if exact_r else 'closed form'}: r(z) is a constant",
            True,
            one,
            val,
            rioul_L,
            t7,
            (),
            notes,
            verified=exact_r,
        )
    check_matrix_size(len(r) - 1, max_len, s)
    T = difference_matrices(r)
    pb = product_bounds(T, max_len=max_len, progress=progress, cancel=cancel)
    upper = m - log2(pb.rho_low)
    lower = max(one, riou, m - log2(pb.rho_high))
    method = f"upper: spectral radius of products up to length {max_len}; lower: norms (Rioul L={rioul_L})"
    exact = False
    if certify:
        pr = invariant_polytope(T, pb.ties or [pb.word], progress=progress, cancel=cancel)
        notes += pr.notes
        if pr.certified and abs(pr.rho - pb.rho_low) <= 1e-9 * pb.rho_low:
            lower = upper
            exact = True
            method = (
                f"certified numerically: invariant polytope ({pr.vertices} vertices) shows the product "
                f"{''.join(map(str, pb.word))} spectrum-maximizing (LP tolerance 1e-10, span tolerance 1e-9)"
            )
        elif np.isfinite(pr.norm_bound):
            lower = max(lower, m - log2(pr.norm_bound))
            method += "; polytope norm"
    if t7 is not None:
        lower = max(lower, t7)
    if not (np.isfinite(lower) and np.isfinite(upper)) or lower > upper + 1e-9 * max(1.0, abs(upper)):
        # dividing out many (1+z)/2 of a float mask amplifies its rounding: no interval is better than a wrong one
        raise ValueError(
            f"the Hölder interval of {_what(s)} cannot be computed reliably: after dividing out "
            f"m = {m} factors (1+z)/2 its bounds disagree (lower {lower:.4g} > upper {upper:.4g})"
            + (f"; {'; '.join(notes)}" if notes else "")
            + "; give the mask exactly (text or fractions) or analyse it with tol=0"
        )
    return Holder(lower, upper, m, method, exact, one, riou, rioul_L, t7, pb.word, notes)


def _what(s) -> str:
    return "the custom-mask scheme" if getattr(s, "name", "") == "mask" else repr(s)
