"""Speed of dxfturn, as ratios measured in one run (not a test).

For each drawing: the time ezdxf needs just to load and save it (the floor any
file-in/file-out tool pays), the time of a dxfturn run without and with fillet
proposals (each proposal is proved by re-sweeping), and their ratios to the floor.
Then the engine itself: closed-form evaluation against the discrete "graphical
method" of the NTUA program (kinematics.md), at equal accuracy targets.

    python scripts/benchmark.py [DRAWING ...] [--aircraft A320] [--repeat 3]
"""
from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import ezdxf
import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from dxfturn.cli import main as dxfturn_main  # noqa: E402
from dxfturn.geometry import turn  # noqa: E402
from dxfturn.kinematics import Motion  # noqa: E402


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def graphical_method(guideline, d, step):
    """The NTUA discrete method: U_i on the line S_i -> U_{i-1}, at distance d from S_i."""
    s = np.arange(0.0, guideline.length + 1e-9, step)
    pts = guideline.point(s)
    u = pts[0] - d * np.array([1.0, 0.0])
    out = [u]
    for p in pts[1:]:
        v = u - p
        u = p + d * v / math.hypot(*v)
        out.append(u)
    return s, np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("drawings", nargs="*", type=Path)
    ap.add_argument("--aircraft", default="A320")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    drawings = args.drawings or [REPO / "samples" / "turn90_metric.dxf", REPO / "samples" / "santorini.dxf"]
    tmp = Path(tempfile.mkdtemp())
    print(f"{'drawing':<24} {'load+save s':>12} {'sweep+checks s':>15} {'ratio':>7} {'+ fillets s':>12} {'ratio':>7}")
    for path in drawings:
        def load_save():
            ezdxf.readfile(path).saveas(tmp / "copy.dxf")

        def run(*extra):
            rc = dxfturn_main([str(path), "--aircraft", args.aircraft, "-o", str(tmp / "out.dxf"), "-q", *extra])
            if rc not in (0, 1):
                raise SystemExit(f"dxfturn failed on {path} (exit {rc})")

        run("--fillet", "none")  # warm-up: imports and the aircraft library cache
        base = best_of(load_save, args.repeat)
        checked = best_of(lambda: run("--fillet", "none"), args.repeat)
        full = best_of(run, args.repeat)
        print(f"{path.name:<24} {base:>12.3f} {checked:>15.3f} {checked / base:>7.0f} {full:>12.3f} {full / base:>7.0f}")

    # engine: exact closed form vs the graphical method on a 90 degree turn, A320-like d
    d, g = 15.3, turn(35.0, 90, 200, 300)
    exact = Motion(g, d)
    print("\nengine on a 90 deg turn, R 35 m, d 15.3 m (U position error vs the closed form)")
    print(f"{'method':<34} {'time ms':>9} {'max error m':>12}")
    for step in (1.0, 0.1, 0.01):
        t = best_of(lambda: graphical_method(g, d, step), args.repeat)
        s, u = graphical_method(g, d, step)
        err = np.max(np.hypot(*(u - exact.pose(s)[0]).T)[s > 2 * d])
        print(f"{'graphical, step ' + format(step, 'g') + ' m':<34} {t * 1e3:>9.2f} {err:>12.2e}")
        te = best_of(lambda: exact.pose(s), args.repeat)
        print(f"{'closed form, same stations':<34} {te * 1e3:>9.2f} {0.0:>12.2e}")


if __name__ == "__main__":
    main()
