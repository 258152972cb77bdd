"""A process for the kernel safety tests: refines with the compiled kernels from several threads at once
and checks every result against the engine's numpy forms.  Prints one JSON line: the kernels' status, the
largest difference from numpy, and the number of results.  ``python -m tests.schemes.kernel_worker
[--threads N] [--announce] [--only linear|kappa] [--load-only [--steps]]`` (``--announce`` prints "compiling"
before the first kernel is built; ``--load-only`` freezes, then loads the kernels from the cache without
compiling, and reports whether they loaded; with ``--steps`` it does so in the steps of
``schemes.kernel_steps``, one after the other, as the studio's switch does)."""

import argparse
import json
import sys
import threading

import numpy as np

from subdivstudio import schemes
from subdivstudio.schemes import driver, kernels

CASES = [("L", {"k": 8}), ("C", {"k": 3}), ("DD", {"n": 3, "k": 2}), ("kappa", {"k": 4})]


def numpy_subdivide(s, P, levels):
    F = P
    for _ in range(levels):
        F = s.numpy_step_closed(F) if s.linear else driver.step_closed(s.S, s.k, F)
    return F


def work(seed, errors, only):
    rng = np.random.default_rng(seed)
    for name, params in CASES:
        if only and (name == "kappa") != (only == "kappa"):
            continue
        s = schemes.make(name, **params)
        for n in (3, 37):  # a triangle (ranges wrap many times); 37 * 2^8 > 2 blocks
            t = np.sort(rng.random(n)) * 2 * np.pi
            P = np.c_[np.cos(t), np.sin(t)] + 0.05 / n * rng.normal(size=(n, 2))
            for levels in (1, 5, 8):
                errors.append(float(np.abs(s.subdivide(P, levels) - numpy_subdivide(s, P, levels)).max()))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--announce", action="store_true")
    ap.add_argument("--only", choices=("linear", "kappa"), help="use one kernel only")
    ap.add_argument("--load-only", action="store_true", help="freeze, then load from the cache (no compile)")
    ap.add_argument("--steps", action="store_true", help="with --load-only: in the studio's steps")
    args = ap.parse_args()
    loaded = None
    if args.load_only and args.steps:
        from subdivstudio.schemes import kernel_steps

        for _, call in kernel_steps.steps():
            loaded = call()
        loaded = bool(loaded)
    elif args.load_only:
        kernels.freeze()
        loaded = kernels.load_cached()
    if args.announce:
        print("compiling", flush=True)
    errors = []
    threads = [threading.Thread(target=work, args=(i, errors, args.only)) for i in range(args.threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    import subdivstudio

    print(
        json.dumps(
            {
                "status": kernels.status(),
                "max_error": max(errors),
                "results": len(errors),
                "module": subdivstudio.__file__,
                "loaded": loaded,
            }
        )
    )
    sys.stdout.flush()


if __name__ == "__main__":
    main()
