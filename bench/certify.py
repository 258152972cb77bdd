"""``python -m bench.certify``: certify (analysis.certificates) on python-flint and on Fractions, for the
C-schemes k <= 4 and the DD schemes n <= 5, k <= 4, timed in one run; the ratio says what the engine
buys.  ``--quick``: C k <= 4 and DD n = 3, k <= 2 only (Fractions takes minutes on the rest)."""

import sys
import time

from subdivstudio import schemes
from subdivstudio.analysis import certificates, exact_engine


def cases(quick: bool):
    out = [("C", {"k": k}) for k in range(5)]
    dd = [(3, k) for k in range(3)] if quick else [(n, k) for n in range(3, 6) for k in range(5)]
    return out + [("DD", {"n": n, "k": k}) for n, k in dd]


def timed(s, engine):
    t = time.perf_counter()
    c = certificates.certify(s, engine=engine)
    return time.perf_counter() - t, c


def main(argv=None):
    quick = "--quick" in (argv if argv is not None else sys.argv[1:])
    engines = exact_engine.available()
    print(
        f"certify: engines {', '.join(engines)}"
        + ("" if "flint" in engines else " (pip install 'subdivision-studio[exact]' for flint)")
    )
    for name, p in cases(quick):
        s = schemes.make(name, **p)
        row = {e: timed(s, e) for e in engines}
        t0, c = row[engines[0]]
        times = "  ".join(f"{e} {t:7.2f} s" for e, (t, _) in row.items())
        ratio = f"  ratio {row['fractions'][0] / t0:5.1f}" if len(row) > 1 else ""
        same = all((x.lower, x.upper, x.verified) == (c.lower, c.upper, c.verified) for _, x in row.values())
        print(
            f"{s!r:<32} [{c.lower:.12f}, {c.upper:.12f}] {c.label:<30} {times}{ratio}"
            f"{'' if same else '  ENGINES DIFFER'}",
            flush=True,
        )


if __name__ == "__main__":
    main()
