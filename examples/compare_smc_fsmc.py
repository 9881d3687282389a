"""Compare conventional SMC with the fully fuzzy-tuned SMC on paper case 1 and print the metrics.

Run: ``python examples/compare_smc_fsmc.py [t_final_s]``.
"""

from __future__ import annotations

import sys

import fuzzysmc


def main(t_final: float = 60.0) -> dict[str, fuzzysmc.Metrics]:
    """Simulate both controllers on the same disturbance realisation (same seed)."""
    names = ("paper_case1_smc", "paper_case1_fsmc_all")
    scenarios = [
        fuzzysmc.load_scenario(n, overrides={"simulation.t_final": t_final}) for n in names
    ]
    results = fuzzysmc.simulate_many(scenarios)
    out = {}
    for sc, res in zip(scenarios, results, strict=True):
        m = fuzzysmc.compute_metrics(res)
        out[sc.controller.label] = m
        print(
            f"{sc.controller.label:>28}: t_reach = {m.t_reach:6.2f} s, IAE = {m.iae:7.2f} m s, "
            f"effort = {m.effort:8.1f} N s, status = {m.status}"
        )
    return out


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
