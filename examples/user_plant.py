"""Your own plant in the python backend: a vehicle whose hull compresses with depth.

The built-in heave model has a constant net weight ``W - B``. A hull that compresses loses
displaced volume with depth, ``V(z) = V0 (1 - κ z)``, so its buoyancy falls and the vehicle gets
heavier as it dives: ``W - B(z) = (W - B0) + ρ g V0 κ z``. This script gives that model to
``fuzzysmc.simulate`` as a user plant (``fuzzysmc.plants.user.PlantModel``: one method,
``acceleration(t, z, w, u, d)``), designs the controller with ``fuzzysmc design`` for the
BlueROV2 Heavy, and compares the depth held with and without the compression.

Run: ``python examples/user_plant.py`` (prints a small table; no files written). The user plants
run in the python backend, about a minute each: the script says on stderr which run it is on and
how long each took.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from numpy.typing import NDArray

import fuzzysmc
from fuzzysmc.design import design
from fuzzysmc.vehicles import load_vehicle

FloatArray = NDArray[np.float64]


class CompressibleHull:
    """The general heave model with a depth-dependent net weight (SI units, depth down)."""

    def __init__(self, kappa: float) -> None:
        v = load_vehicle("bluerov2_heavy")  # in the water its file names (fresh by default)
        self.mass, self.d_l, self.d_q = v.mass, v.d_l, v.d_q
        self.net_weight0 = v.net_weight  # N at the surface
        # N/m, buoyancy lost per metre: rho g V0 kappa, in the vehicle's own water and gravity
        self.stiff = v.water_density * v.gravity * v.displaced_volume * kappa

    def acceleration(
        self, t: float, z: FloatArray, w: FloatArray, u: FloatArray, d: FloatArray
    ) -> FloatArray:
        net_weight = self.net_weight0 + self.stiff * z  # N, positive sinks
        drag = self.d_q * w * np.abs(w) + self.d_l * w
        out: FloatArray = (u - drag + net_weight - d) / self.mass
        return out


def main(t_final: float | None = None) -> dict[str, tuple[float, float]]:
    """Print and return ``{hull: (final depth m, mean thrust of the last 20 s N)}``."""
    sc = design("bluerov2_heavy", step=10.0, controller="fsmc_all").scenario
    if t_final is not None:
        sc = sc.with_overrides({"simulation.t_final": t_final})
    out: dict[str, tuple[float, float]] = {}
    print(f"{'hull':<28} {'z(end) m':>9} {'mean u, last 20 s (N)':>22}")
    runs = (
        ("rigid (built-in model)", None),
        ("rigid (user plant)", CompressibleHull(kappa=0.0)),
        ("compressible, 1 %/10 m", CompressibleHull(kappa=0.001)),
    )
    for i, (label, plant) in enumerate(runs, 1):
        backend = "python backend" if plant else "C runtime when built"
        print(
            f"[{i}/{len(runs)}] {label}: {sc.simulation.t_final:g} s simulated ({backend}) ...",
            file=sys.stderr,
            flush=True,
        )
        t0 = time.perf_counter()
        res = fuzzysmc.simulate(sc, plant=plant) if plant else fuzzysmc.simulate(sc)
        print(f"[{i}/{len(runs)}] done in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        tail = res.time >= res.time[-1] - 20.0
        out[label] = (float(res.z[-1]), float(np.mean(res.traces["u_applied"][tail])))
        print(f"{label:<28} {out[label][0]:9.3f} {out[label][1]:22.2f}")
    return out


if __name__ == "__main__":
    main()
