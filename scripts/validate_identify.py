"""Coverage check of the heave identification on seeded synthetic logs (1 cm noise, 10 Hz).

For every shipped vehicle: N logs of the vehicle flying the `fuzzysmc excite` manoeuvre, fitted by
`fuzzysmc.identify.fit`; prints, per parameter, the fraction of logs whose 95 % interval holds the
true value (target >= 90 %) and the largest error (target < 5 % for m + m_a and d_q). Exit code 1
when a target is missed. A small version runs in CI (tests/identify/test_coverage.py).

    .venv/bin/python scripts/validate_identify.py            # 50 logs per vehicle
    .venv/bin/python scripts/validate_identify.py --n 10 --vehicles bluerov2_heavy
    .venv/bin/python scripts/validate_identify.py --vehicles bluerov2_heavy --n 20 \
        --cases nominal,delay,lag,coloured,convex,t200,symmetric --table

--cases adds logs that depart from the model (fuzzysmc.identify.coverage.CASES: a delay, a lag,
coloured noise, a convex thrust curve, the T200's measured curve acting while the log states the
linear map, a symmetric map stating too much reverse thrust); their targets are reported but only
the nominal case decides the exit code (a thrust-curve error is a bias no interval can hold).
--table ends with the Markdown table of docs/vehicles.md (coverage and largest error per case).
"""

from __future__ import annotations

import argparse
import math
import sys
import time

from fuzzysmc.identify.coverage import CASES, coverage_check
from fuzzysmc.identify.fit import PARAMETERS
from fuzzysmc.vehicles import list_vehicles, load_vehicle


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--n", type=int, default=50, help="logs per vehicle (default 50)")
    ap.add_argument("--vehicles", default=",".join(list_vehicles()), help="comma-separated names")
    ap.add_argument("--noise", type=float, default=0.01, help="depth noise std (m)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the first log")
    ap.add_argument("--cases", default="nominal", help=f"comma-separated: {', '.join(CASES)}")
    ap.add_argument("--table", action="store_true", help="end with the Markdown table")
    args = ap.parse_args()
    ok = True
    rows: list[str] = []
    runs = [(n, c) for n in args.vehicles.split(",") for c in args.cases.split(",")]
    for name, case in runs:
        t0 = time.perf_counter()
        cov = coverage_check(load_vehicle(name), args.n, args.noise, seed0=args.seed, case=case)
        print(
            f"{name} [{case}: {CASES[case]}]: {cov.n_logs} logs, {time.perf_counter() - t0:.0f} s"
        )
        cells = []
        for p in ("mass", "d_l", "d_q", "net_weight", "delay", "lag"):
            if p not in cov.true:
                continue
            frac, rel = cov.fraction(p), cov.max_rel_error[p]
            cov_s = f"**{100 * frac:.0f} %**" if frac < 0.9 else f"{100 * frac:.0f} %"
            err_s = (
                f"{100 * rel:.2g} %"
                if p in ("mass", "d_q", "d_l") and math.isfinite(rel)
                else f"{cov.max_abs_error[p]:.2g} {PARAMETERS[p][1]}"
            )
            cells.append(f"{cov_s}, {err_s}")
        while len(cells) < 5:
            cells.append("—")
        rows.append(f"| `{name}` {case} ({cov.n_logs}) | " + " | ".join(cells) + " |")
        for p, tv in cov.true.items():
            frac = cov.fraction(p)
            rel = cov.max_rel_error[p]
            rel_s = f"{100 * rel:.2f} %" if math.isfinite(rel) else "—"
            print(
                f"  {PARAMETERS[p][0]:<8} true {tv:>10.5g}  covered {cov.covered[p]:>3}/{cov.n_logs}"
                f" ({100 * frac:.0f} %)  max |error| {cov.max_abs_error[p]:.3g} ({rel_s})"
            )
            if case != "nominal":
                continue
            ok &= frac >= 0.9
            if p in ("mass", "d_q"):
                ok &= rel < 0.05
    if args.table:
        print("\n| case (logs) | `m + m_a` | `d_l` | `d_q` | `W − B` | delay / lag |")
        print("|---|---|---|---|---|---|")
        print("\n".join(rows))
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
