"""Replaying one run of a study: its scenario as TOML, which ``fuzzysmc run`` simulates again.

Examples
--------
>>> import fuzzysmc, tomllib
>>> from fuzzysmc.montecarlo import make_study, replay_toml
>>> study = make_study(fuzzysmc.load_scenario("montecarlo_paper"), runs=100)
>>> sc = fuzzysmc.parse_scenario(replay_toml(study, 42, "fsmc_all"))
>>> sc.digest() == study.run_scenario(42, "fsmc_all").digest()
True
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from fuzzysmc.montecarlo.sampling import Study, make_study
from fuzzysmc.scenario import ScenarioError, scenario_from_dict

__all__ = ["replay_toml", "study_from_info"]


def replay_toml(study: Study, run: int, controller: str | None = None) -> str:
    """The TOML scenario of run ``run`` with ``controller`` (default: the baseline)."""
    import tomli_w

    sc = study.run_scenario(run, controller)
    head = (
        f"# Run {run} of the Monte Carlo study of {study.base.name!r} (root seed {study.seed}), "
        f"controller {controller or study.baseline!r}.\n"
        f"# Study fingerprint {study.fingerprint()}.\n"
    )
    return head + tomli_w.dumps(sc.to_dict())


def study_from_info(info: dict[str, Any]) -> Study:
    """Rebuild the :class:`Study` recorded in a results table (``read_results``).

    Raises
    ------
    ScenarioError
        The recorded definition does not rebuild into the same study (fingerprint mismatch).
    """
    d = info["study"]
    mc = {
        "runs": d["runs"],
        "seed": d["seed"],
        "chunk_size": d["chunk_size"],
        "controllers": d["controllers"],
        "baseline": d["baseline"],
        "vary": d["vary"],
        "failure": d["failure"],
        "bootstrap": d["bootstrap"],
    }
    data = dict(d["scenario"])
    data["montecarlo"] = mc
    sc = scenario_from_dict(data, source="results table")
    study = make_study(sc, controllers=d["controller_order"], backend="python")
    study = replace(study, backend=d["backend"])
    if study.fingerprint() != info.get("fingerprint"):
        raise ScenarioError(
            ["the study recorded in the table does not rebuild identically (fingerprint mismatch)"],
            "results table",
        )
    return study
