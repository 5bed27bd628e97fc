"""Regenerate the expected results that tests/test_expect.py checks: one command.

    python scripts/update_expected.py            # every case of tests/expected/cases.toml
    python scripts/update_expected.py santorini  # only these cases

Each case (drawing, aircraft, options) is run through :func:`dxfturn.run` and its
expected results written to ``tests/expected/NAME.json`` exactly as
``dxfturn run DRAWING ... --save-expected`` writes them: sorted keys, values rounded to
a tenth of their tolerance, no time stamp, so that a run on unchanged code rewrites
identical files and ``git diff`` shows only what really moved. Cases whose drawing is
missing (``../shared`` absent) are left as they are, with a message. Run it after a
change that moves results on purpose, and read the diff before committing it.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EXPECTED = REPO / "tests" / "expected"
sys.path.insert(0, str(REPO))

from dxfturn.regress.cases import expected_from_case, load_cases  # noqa: E402
from dxfturn.regress.store import save_expected  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="cases to regenerate (default: all)")
    args = ap.parse_args(argv)
    cases = load_cases(EXPECTED / "cases.toml", REPO)
    unknown = sorted(set(args.names) - set(cases))
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; cases: {', '.join(cases)}")
    for name, case in cases.items():
        if args.names and name not in args.names:
            continue
        if not case["drawing"].is_file():
            print(f"{name}: {case['drawing']} not found, kept as it is")
            continue
        t = time.perf_counter()
        save_expected(expected_from_case(case), EXPECTED / f"{name}.json")
        print(f"{name}: wrote tests/expected/{name}.json ({time.perf_counter() - t:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
