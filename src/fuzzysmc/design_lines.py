"""The text of a designed scenario that :mod:`fuzzysmc.design` writes: its numbers, the fuzzy tuners'
tables, the estimator's noise densities and the comments of a reduced throttle and a command-noise
limit (each number beside the reason it has)."""

from __future__ import annotations

import math

from fuzzysmc.design_rate import IMU_ACCEL_PSD, IMU_BIAS_PSD, Loop
from fuzzysmc.vehicles import Vehicle

__all__ = ["DEFAULT_LOOP", "estimator_lines", "gain_noise_lines", "num", "tuner_lines"]

DEFAULT_LOOP = Loop()  # its estimator's noise densities are written only when not the defaults


def num(x: float) -> str:
    """A TOML number with 6 significant digits (``inf`` as TOML's)."""
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{float(f'{x:.6g}')!r}"


def tuner_lines(
    controller: str, lam_max: float, e_rng: float, ed_rng: float, k: float, e_why: str, ed_why: str
) -> list[str]:
    """The fuzzy tuners' tables of ``controller``: ranges ``e_rng`` (m, derived as ``e_why``) and
    ``ed_rng`` (m/s, ``ed_why``), slope singletons up to ``lam_max``, gains ``K, 1.5 K, 2 K``."""
    lines: list[str] = []
    if controller in ("fsmc_slope", "fsmc_all"):
        sl = [lam_max * f / 0.3 for f in (0.1, 0.15, 0.2, 0.25, 0.3)]
        lines += [
            "[controller.slope]  # ranges: e over dz, e_dot over lam dz; singletons: the paper's "
            "0.1..0.3 scaled to lam_max",
            f"inputs.e = {{ range = {num(e_rng)} }}",
            f"inputs.e_dot = {{ range = {num(ed_rng)} }}",
            "singletons = { "
            + ", ".join(
                f"{t} = {num(x)}" for t, x in zip(("VS", "S", "M", "L", "VL"), sl, strict=True)
            )
            + " }",
            "",
        ]
    if controller in ("fsmc_intercept", "fsmc_all"):
        g = 0.25 * ed_rng
        terms = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
        vals = [g * f for f in (-1.0, -2.0 / 3.0, -1.0 / 3.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)]
        lines += [
            "[controller.intercept]  # singletons +-0.25 of the e_dot range (the paper: +-0.5 of "
            "2 m/s)",
            f"inputs.e = {{ range = {num(e_rng)} }}",
            f"inputs.e_dot = {{ range = {num(ed_rng)} }}",
            "singletons = { "
            + ", ".join(f"{t} = {num(x)}" for t, x in zip(terms, vals, strict=True))
            + " }",
            "",
        ]
    if controller in ("fsmc_gain", "fsmc_all"):
        lines += [
            "[controller.gain]  # s over lam dz; singletons K, 1.5 K, 2 K: the smallest meets "
            "Theorem 1",
            f"inputs.s = {{ range = {num(ed_rng)} }}",
            f"singletons = {{ S = {num(k)}, M = {num(1.5 * k)}, L = {num(2.0 * k)} }}",
            "",
        ]
    return lines


def estimator_lines(loop: Loop) -> list[str]:
    """The estimator's noise densities, when not the defaults."""
    d = DEFAULT_LOOP
    if loop.estimator == "imu":  # simulated by the model filter at the IMU's noise densities
        return [
            f"accel_psd = {num(IMU_ACCEL_PSD)}  # m^2/s^3, the IMU's (fuzzysmc mavlink --estimator imu)",
            f"bias_psd = {num(IMU_BIAS_PSD)}  # m^2/s^5, the IMU bias's random walk",
        ]
    if loop.estimator == "kalman" and loop.jerk_psd != d.jerk_psd:
        return [f"jerk_psd = {num(loop.jerk_psd)}  # m^2/s^5, the filter's process noise"]
    if loop.estimator == "model" and (loop.accel_psd, loop.bias_psd) != (d.accel_psd, d.bias_psd):
        return [
            f"accel_psd = {num(loop.accel_psd)}  # m^2/s^3",
            f"bias_psd = {num(loop.bias_psd)}  # m^2/s^5",
        ]
    return []


def gain_noise_lines(full: Vehicle, v: Vehicle, gain: float, budget: float,
                      phi_cmd: float) -> list[str]:  # fmt: skip
    """The comments of the pilot gain and the command-noise limit (none when unused)."""
    lines = []
    if gain != 1.0:
        lines.append(
            f"# throttle gain {gain:g}: thrust {num(v.thrust_limits[1])} N down, "
            f"{num(-v.thrust_limits[0])} N up of the full {num(full.thrust_limits[1])} / "
            f"{num(-full.thrust_limits[0])} N (every number here is sized for it)"
        )
    if math.isfinite(budget):
        lines.append(
            f"# command noise: (K/phi)(sigma_w + lam sigma_z) <= {budget:g} N -> phi >= "
            f"{phi_cmd:.4g} m/s"
        )
    return lines
