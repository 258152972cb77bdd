"""What every scheme offers: ``step``, ``subdivide``, ``name``, ``params`` (docs/architecture.md, public API)."""

from __future__ import annotations

import numpy as np

from . import inputs, validate


class Cancelled(Exception):
    """Raised by ``subdivide`` when its ``cancel`` callback returns True."""


class Scheme:
    """A univariate subdivision scheme acting on polygons of shape (n, d).

    Subclasses implement ``_begin`` (validated, possibly transformed input), ``_step_closed``,
    ``_step_open`` and ``_end``; this class owns validation, budgets and the level loop.
    """

    name: str = ""
    linear: bool = True
    dims: tuple[int, ...] = (1, 2, 3)
    #: output-sized float64 arrays held at once at the peak of ``subdivide`` (the memory budget's factor;
    #: measured with tracemalloc in tests/schemes/test_hostile.py)
    peak_copies = 5.0

    def __init__(self, name: str, params: dict):
        self.name = name
        self.params = dict(params)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"schemes.make({self.name!r}{', ' if args else ''}{args})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Scheme) and (self.name, self.params) == (other.name, other.params)

    def __hash__(self):
        return hash((self.name, tuple(sorted((k, repr(v)) for k, v in self.params.items()))))

    # to implement ---------------------------------------------------------------------------------
    def min_points(self, closed: bool) -> int:
        raise NotImplementedError

    def output_count(self, n: int, levels: int, closed: bool) -> int:
        raise NotImplementedError

    def _step_closed(self, F):
        raise NotImplementedError

    def _subdivide_closed(self, F, levels: int, tick=None):
        for i in range(levels):
            F = self._step_closed(F)
            if tick is not None:
                tick(i + 1)
        return F

    def _direct_closed(self, F, levels: int, tick=None):
        """A compiled path for all levels of a closed polygon that is scale-equivariant by itself and
        returns checked, finite points (no normalise/denormalise passes over the output), or None: then
        the generic path runs.  None here."""
        return None

    def _step_open(self, F, state):
        """Return (G, state')."""
        raise NotImplementedError

    def _begin(self, P, closed):
        return P, None

    def _end(self, Q, ctx):
        return Q

    # public ---------------------------------------------------------------------------------------
    def check(self, P, closed: bool = True) -> np.ndarray:
        """Validate a control polygon for this scheme.

        Parameters
        ----------
        P : array_like, shape (n, d)
            The control polygon.
        closed : bool, default True
            Whether the polygon is closed (the least number of points depends on it).

        Returns
        -------
        ndarray, shape (n, d), float64

        Raises
        ------
        ValueError
            For a shape the scheme does not take, too few points, non-finite coordinates, or geometry the
            scheme cannot refine (docs/degenerate-geometry.md).
        """
        return validate.points(P, self.min_points(closed), closed, self.label(), self.dims)

    def label(self) -> str:
        return repr(self)

    def step(self, P, *, closed: bool | None = None) -> np.ndarray:
        """One subdivision step (``subdivide(P, 1, closed=closed)``)."""
        return self.subdivide(P, levels=1, closed=closed)

    def subdivide(self, P, levels: int = 1, *, closed: bool | None = None, progress=None, cancel=None) -> np.ndarray:
        """``levels`` subdivision steps.

        Parameters
        ----------
        P : array_like, shape (n, d) or (m, n, d), or an object with ``.points``
            The control polygon (d = 1, 2 or 3; the scheme may ask for fewer), a batch of m polygons of n
            points each, or a mesh such as a ``pyvista.PolyData`` (its points in its lines' order; see
            schemes.inputs).
        levels : int
            The number of steps (an integer: 2.0 is a TypeError).
        closed : bool, optional, keyword-only
            Whether the polygon is closed (its indices wrap).  Default: from a mesh's line connectivity
            if it has one, else True.
        progress : callable, optional
            ``progress(fraction, message)``, called after each level.
        cancel : callable, optional
            Returning True stops between levels with :class:`schemes.Cancelled` (for long requests run
            off a GUI thread).

        Returns
        -------
        numpy.ndarray
            float64, shape (N, d), or (m, N, d) for a batch.

        Raises
        ------
        TypeError
            ``P`` is not numbers (None, a string, complex values), ``levels`` not an integer,
            ``closed`` not a bool.
        ValueError
            A wrong shape, non-finite coordinates, too few points, a result over the memory budget,
            or input the scheme cannot refine (see the scheme)."""
        levels = validate.nonneg_int(levels, "levels")
        P, closed = inputs.polygon_input(P, closed)
        A = validate.real_array(P)
        if A.ndim == 3:
            return self._subdivide_batch(A, levels, closed, progress, cancel)
        if A.ndim != 2:
            raise ValueError(f"points must be an (n, d) array or a batch (m, n, d) of polygons, got shape {A.shape}")
        F = self.check(A, closed)
        validate.check_budget(self.output_count(len(F), levels, closed), F.shape[1], self.peak_copies_for(closed))

        def tick(done):
            if progress is not None:
                progress(done / max(levels, 1), f"level {done}/{levels}")
            if cancel is not None and cancel():
                raise Cancelled(f"subdivision cancelled after {done} of {levels} levels")

        watch = tick if (progress is not None or cancel is not None) else None
        if closed and levels:
            Q = self._direct_closed(F, levels, watch)
            if Q is not None:
                return Q
        # every scheme is run on points scaled by a power of two into [-1, 1] (exact) and scaled back:
        # subdivide(s P) = s subdivide(P) to rounding for any s, with no over- or underflow inside
        F, e = validate.normalise(F)
        F, ctx = self._begin(F, closed)
        if closed:
            F = self._subdivide_closed(F, levels, watch)
        else:
            state = None
            for i in range(levels):
                F, state = self._step_open(F, state)
                if watch is not None:
                    watch(i + 1)
        Q = self._end(F, ctx)
        if not np.all(np.isfinite(Q)):
            raise ValueError(f"{self.label()}: the result is not finite (the input is too degenerate for this scheme)")
        return np.ascontiguousarray(validate.denormalise(Q, e, self.label()), dtype=float)

    def _subdivide_batch(self, A: np.ndarray, levels: int, closed: bool, progress, cancel) -> np.ndarray:
        """Each of the m polygons of ``A`` (m, n, d) subdivided alike: (m, N, d)."""
        m, n, d = A.shape
        if n < self.min_points(closed):
            self.check(A[0] if m else np.zeros((n, d)), closed)  # the scheme's own message
        N = self.output_count(n, levels, closed)
        validate.check_budget(N * m + N * self.peak_copies_for(closed), d, 1.0)
        out = np.empty((m, N, d))
        for i in range(m):
            inner = (
                None if progress is None else (lambda f, msg, i=i: progress((i + f) / m, f"polygon {i + 1}/{m}: {msg}"))
            )
            try:
                out[i] = self.subdivide(A[i], levels, closed=closed, progress=inner, cancel=cancel)
            except ValueError as exc:
                raise ValueError(f"polygon {i} of the batch of {m}: {exc}") from None
        return out

    def peak_copies_for(self, closed: bool) -> float:
        """The memory budget's factor for this scheme and polygon kind (see ``peak_copies``)."""
        return self.peak_copies

    # linear schemes -------------------------------------------------------------------------------
    def symbol(self):
        """The symbol of one step as a :class:`Laurent` polynomial (linear schemes only).

        Raises
        ------
        ValueError
            For a non-linear scheme (``kappa``).
        """
        raise ValueError(f"{self.label()} is non-linear: it has no mask or symbol")

    def mask(self):
        """The one-step mask of a stationary linear scheme.

        Returns
        -------
        Mask
            ``(coeffs, offset)`` with ``(T f)_i = sum_p a_(i-2p) f_p``: usable by
            ``scipy.signal.upfirdn(coeffs, f, up=2)`` and, as ``rec_lo``, by PyWavelets' filter banks.

        Raises
        ------
        ValueError
            For a non-linear scheme, or a global variational scheme (its mask is infinite: use
            ``symbol(tol)`` for a truncation).
        """
        from .mask import Mask

        if hasattr(self, "factored_symbol"):
            raise ValueError(
                f"{self.label()} is a global scheme: its mask is infinite (use symbol(tol) for a truncation)"
            )
        if hasattr(self, "exact_response"):
            c, offset = self.exact_response()
            return Mask(np.array([float(x) for x in c]), int(offset), c)
        t = self.response() if hasattr(self, "response") else self.symbol()
        return Mask(np.real(t.coeffs).astype(float), int(t.offset))
