"""The scenario suite: every controller on every realism scenario, and a leaderboard.

``fuzzysmc suite`` (or :func:`run_suite`) builds one Monte Carlo study per suite scenario (on the paper's
vehicle: paper cases 1 and 2, a realistic thruster, 10 Hz control from a noisy sensor, waves, a
current, a payload drop; on REMUS 100 (Fossen's model), BlueROV2 Heavy and BlueROV2, the scenario
``fuzzysmc design`` derives)
with the same controllers, runs each through :func:`fuzzysmc.montecarlo.run_study` (atomic Parquet chunks,
resumable), and writes a leaderboard: per scenario × controller the mean and a 95 % BCa bootstrap
interval of the key metrics, the failure rate with its Wilson interval, a rank, and figures. See
``docs/suite.md``.

Every controller is derived from the scenario's own ``[controller]`` table, its design point (its
``lam``, ``k``, ``phi``, ``error`` convention, nominal model and tuners; the PID, super-twisting and
cascaded gains scaled from it), so each scenario's sensor, estimator and actuator apply to all of
them; all controllers of a scenario see the same sampled runs (common random numbers), and since the
root seed is shared, run ``i`` has the same noise seed in every scenario.

Output directory::

    suite.json                 the suite definition (written first; ``--resume`` checks it)
    studies/<scenario>/        one Monte Carlo study directory each (docs/montecarlo.md)
    leaderboard.md .csv .json  the leaderboard
    plots/iae_vs_baseline.png plots/chattering_vs_iae.png plots/effort_vs_iae.png
    index.md                   what is where, the overview tables and the figures

The package: :mod:`~fuzzysmc.suite.definition` (scenarios, controllers, the studies),
:mod:`~fuzzysmc.suite.orchestration` (running them), :mod:`~fuzzysmc.suite.leaderboard` (its
statistics, from :mod:`fuzzysmc.stats`), :mod:`~fuzzysmc.suite.rendering` (Markdown, CSV),
:mod:`~fuzzysmc.suite.plots` (figures) and :mod:`~fuzzysmc.suite.outputs` (writing them); the
command ``fuzzysmc suite`` is :mod:`fuzzysmc.cli.suite`.

Examples
--------
>>> from fuzzysmc.suite import SUITE_CONTROLLERS, SUITE_SCENARIOS, SUITE_VEHICLES
>>> [key for key, _ in SUITE_SCENARIOS][:2]
['paper_case1', 'paper_case2']
>>> SUITE_VEHICLES
('paper', 'remus100', 'bluerov2_heavy', 'bluerov2')
>>> len(SUITE_CONTROLLERS)
10
"""

from fuzzysmc.suite.definition import (
    BASELINE,
    DEFAULT_RUNS,
    DEFAULT_SEED,
    LEADERBOARD_METRICS,
    SUITE_CONTROLLERS,
    SUITE_SCENARIOS,
    SUITE_VEHICLES,
    SuiteError,
    SuiteInterrupted,
    SuiteOutcome,
    suite_controllers,
)
from fuzzysmc.suite.leaderboard import build_leaderboard
from fuzzysmc.suite.orchestration import run_suite
from fuzzysmc.suite.rendering import leaderboard_csv, leaderboard_markdown, overview_markdown

__all__ = [
    "BASELINE",
    "DEFAULT_RUNS",
    "DEFAULT_SEED",
    "LEADERBOARD_METRICS",
    "SUITE_CONTROLLERS",
    "SUITE_SCENARIOS",
    "SUITE_VEHICLES",
    "SuiteError",
    "SuiteInterrupted",
    "SuiteOutcome",
    "build_leaderboard",
    "leaderboard_csv",
    "leaderboard_markdown",
    "overview_markdown",
    "run_suite",
    "suite_controllers",
]
