#!/usr/bin/env python3
"""The SITL lane: the whole user path against ArduSub SITL with its default parameters.

    python scripts/sitl_lane.py --out docs/sitl [--sitl ../shared/ardusub-sitl/bin/ardusub]
        [--speedup 10] [--home-alt 584] [--step 5] [--duration 90] [--rate 20] [--faults]

Starts the SITL binary with its default parameter file (``sub-6dof.parm`` beside it) and SITL's
default home (584 m above sea level) in a temporary directory, on the first free instance
(``-I N``: MAVLink on tcp 5760 + 10 N), and on it, as a user would:

1. arms (confirmed by the heartbeat, retried while the EKF initialises) in MANUAL;
2. **excite**: flies the closed-loop-safe excitation (``fuzzysmc excite --closed-loop``'s
   manoeuvre: a weak depth loop on the vehicle file's prior holding 3.5 m, plus a PRBS), recording
   a telemetry log ``excite.tlog``; surfaces;
3. **identify**: ``fuzzysmc identify excite.tlog --vehicle VEHICLE --out identified.toml``;
4. **design**: ``fuzzysmc design identified.toml --step STEP --rate RATE --sensor-rate 10
   --estimator model --sensor-noise σ --pilot-gain G --command-noise N --shape-speed F`` (σ the
   pressure depth's noise measured at rest, G the gain the vehicle reports);
5. **fly** the step from the surface for ``--duration`` s with that design as written, through
   ``fuzzysmc mavlink`` on SITL's second MAVLink port (``--clock autopilot --speed SPEEDUP
   --thrust-map curve --curve-blend 0 --rest=1``, the command in ``fsmc_bridge.cmd``) while this
   script only watches on the first (SITL's true state ``SIM_STATE``, the EKF, the motor
   outputs); surfaces;
6. with ``--faults``, flies it again with a disarm and re-arm, ALT_HOLD and back to MANUAL, and
   the bridge killed (:data:`FAULTS`), and records what the vehicle did (``lane.json`` ``faults``);
7. **ALT_HOLD**: ArduSub's own depth hold on the same step (the depth target sent in ALT_HOLD,
   :mod:`fuzzysmc.mavlink.outer`), stopped (MANUAL, neutral) beyond ``--abort-depth``;

judges both step flights the same way (:mod:`fuzzysmc.mavlink.judge`) on SITL's true depth, on
its EKF depth and on the pressure depth (:data:`DEPTHS`) and writes ``lane.md`` (the table),
``lane.json`` (numbers and sanity facts), ``lane.png`` (depth, thrust command and PWM against
time) and the flight logs into ``--out``. SITL and the bridge are killed on every exit path
(normal, error, SIGINT, SIGTERM). Exit 0 when the lane ran (whatever the verdict), 1 when a step
failed (the message says which), 2 for a usage error.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
_SITL_REL = Path("shared") / "ardusub-sitl" / "bin" / "ardusub"


def default_sitl() -> Path:
    """``$FUZZYSMC_ARDUSUB_SITL``, else ``../shared/ardusub-sitl/bin/ardusub`` from the checkout (or
    from a parent of it: a git worktree sits deeper), else the ``../shared`` path itself."""
    env = os.environ.get("FUZZYSMC_ARDUSUB_SITL")
    if env:
        return Path(env)
    for base in REPO.parents:
        if (base / _SITL_REL).is_file():
            return base / _SITL_REL
    return REPO.parent / _SITL_REL


HOME = "-35.363261,149.165230,{alt},353"  # SITL's default location (sim_vehicle.py's CMAC)
IDENTIFY_OPTIONS = ("--servo-signs", "1,1,1,1", "--no-fit-lag")
SITL_WATER = 1024.0
"""kg/m³: the density SITL's water barometer uses (sea water)."""
"""SITL's ``vectored_6dof`` drives its four vertical outputs alike (all above 1500 µs to dive, as
measured), not with the real frame's alternating signs; its thrusters have no first-order lag
that the log could separate from the transport delay (only their combination is determined)."""
FIRST_THRUST_US = 5.0  # µs away from the first logged PWM: the first thrust


def _free_instance(first: int = 1, last: int = 60) -> int:
    """The first SITL instance whose TCP ports (5760 + 10 N .. + 3) are all free."""
    for n in range(first, last + 1):
        ok = True
        for port in range(5760 + 10 * n, 5764 + 10 * n):
            with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
                try:
                    s.bind(("127.0.0.1", port))
                except OSError:
                    ok = False
                    break
        if ok:
            return n
    raise RuntimeError(f"no free SITL instance in {first}..{last}")


class _Stop(Exception):
    pass


def _raise_stop(signum: int, frame: Any) -> None:
    raise _Stop(f"signal {signum}")


@contextlib.contextmanager
def sitl(binary: Path, parm: Path, home_alt: float, speedup: float, workdir: Path) -> Iterator[int]:
    """Run SITL (its own process group) while the context is entered; yield its MAVLink port."""
    inst = _free_instance()
    cmd = [
        str(binary), "--model", "vectored_6dof", "--speedup", f"{speedup:g}", f"-I{inst}", "-w",
        "--defaults", str(parm), "--home", HOME.format(alt=f"{home_alt:g}"),
        "--sim-address=127.0.0.1",
    ]  # fmt: skip
    log = open(workdir / "sitl.out", "wb")  # noqa: SIM115
    proc = subprocess.Popen(cmd, cwd=workdir, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)  # fmt: skip
    old = {s: signal.signal(s, _raise_stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield 5760 + 10 * inst
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        log.close()
        for s, h in old.items():
            signal.signal(s, h)


def _fuzzysmc(session: Any, *args: str) -> str:
    """Run ``python -m fuzzysmc ARGS`` while keeping the vehicle's links alive (neutral input)."""
    proc = subprocess.Popen([sys.executable, "-m", "fuzzysmc", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)  # fmt: skip
    nxt = session.boot_time
    while proc.poll() is None:
        session.pump(0.02)
        if session.boot_time >= nxt:
            session.manual_control(500)
            nxt = session.boot_time + 0.2
    text = proc.stdout.read() if proc.stdout is not None else ""
    if proc.returncode != 0:
        raise RuntimeError(f"fuzzysmc {' '.join(args)} exited {proc.returncode}:\n{text}")
    return text


_KEYS = ("iae_first_thrust", "iae_target", "settling", "overshoot_pct", "final_error", "pwm_std",
         "max_depth", "max_error_last_20s")  # fmt: skip
_PRIOR = {"m + m_a": "mass", "d_l": "d_l", "d_q": "d_q", "W - B": "net_weight"}


def _identify(session: Any, tlog: Path, name: str, prior: Any, ident: Path,
              out: Path, density: float) -> tuple[str, list[str]]:  # fmt: skip
    """``fuzzysmc identify`` of the excitation log; a parameter it says the log does not excite
    is held at the prior's value in a second fit (and reported), so the path goes on."""
    args = ["identify", str(tlog), "--vehicle", name, "--out", str(ident), "--force",
            "--no-figures", *IDENTIFY_OPTIONS, f"--water-density={density:g}",
            "--report", str(out / "identify_report")]  # fmt: skip
    try:
        return _fuzzysmc(session, *args), []
    except RuntimeError as exc:
        text = str(exc)
    fixed = [key for label, key in _PRIOR.items() if f"{label}: not excited" in text]
    if not fixed:
        raise RuntimeError(text)
    fixes = [f"--fix={k}={getattr(prior, 'mass' if k == 'mass' else k):.6g}" for k in fixed]
    return text + "\n" + _fuzzysmc(session, *args, *fixes), fixed


class _Surface:
    """Ascend at ``fraction`` of the up thrust until the depth is above ``level`` (m), then 0."""

    def __init__(self, up_thrust: float, level: float = 0.15) -> None:
        self.up, self.level, self.done = up_thrust, level, False

    def thrust(self, t: float, depth: float, fresh: bool) -> float:
        self.done = self.done or depth < self.level
        return 0.0 if self.done else self.up

    def target(self, t: float) -> float:
        return 0.0


def _smooth(t: list[float], z: list[float], window: float) -> list[float]:
    """The centred moving average of ``z`` over ``window`` seconds (``0``: ``z`` itself)."""
    if window <= 0.0:
        return z
    import numpy as np

    ta, za = np.asarray(t), np.asarray(z)
    lo = np.searchsorted(ta, ta - window / 2.0, side="left")
    hi = np.searchsorted(ta, ta + window / 2.0, side="right")
    c = np.concatenate([[0.0], np.cumsum(za)])
    return list((c[hi] - c[lo]) / (hi - lo))


def _first_thrust(t: list[float], pwm: list[float]) -> float:
    base = next((p for p in pwm if math.isfinite(p)), 1500.0)
    for ti, p in zip(t, pwm, strict=True):
        if math.isfinite(p) and abs(p - base) > FIRST_THRUST_US:
            return ti
    return math.nan


def _figure(path: Path, flights: dict[str, Any], step: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for name, f in flights.items():
        t = f.log.column("time")
        zt = f.log.column("true_depth")
        z0 = next((x for x in zt if math.isfinite(x)), 0.0)  # zeroed at the start, as judged
        (line,) = ax[0].plot(t, [x - z0 for x in zt], label=f"{name}: true depth (SIM_STATE)")
        ax[0].plot(t, f.log.column("depth"), color=line.get_color(), lw=0.5, alpha=0.35,
                   label=f"{name}: pressure depth")  # fmt: skip
        ax[2].plot(t, f.log.column("pwm"), label=name)
        if getattr(f, "bridge", None):
            tb = [float(r["time"]) for r in f.bridge]
            ax[1].plot(tb, [float(r["thrust"]) for r in f.bridge], label=f"{name}: thrust")
    ax[0].axhline(step, color="k", lw=0.6, ls="--", label="target")
    ax[0].invert_yaxis()
    ax[0].set_ylabel("depth (m, down)")
    ax[1].set_ylabel("thrust command (N, down)")
    ax[1].set_title("ALT_HOLD: no thrust command sent (ArduSub's own controller)", fontsize=8)
    ax[2].set_ylabel("vertical PWM (µs)")
    ax[2].set_xlabel("time since the step (s, autopilot clock)")
    for x in ax:
        x.grid(alpha=0.3)
        x.legend(fontsize=7)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)


def _fmt(x: float, nd: int = 2) -> str:
    return "never" if not math.isfinite(x) else f"{x:.{nd}f}"


def _table(rows: dict[str, dict[str, dict[str, Any]]], facts: dict[str, Any]) -> str:
    head = (
        "| flight | judged on | IAE from first thrust (m s) | IAE from target (m s) | "
        "settling 2 % (s) | overshoot (%) | final-20-s error (m) | max error last 20 s (m) | "
        "PWM std holding (µs) | max depth (m) | end |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = [
        f"| {name} | {label} | {_fmt(r['iae_first_thrust'])} | {_fmt(r['iae_target'])} | "
        f"{_fmt(r['settling'])} | {_fmt(r['overshoot_pct'])} | {_fmt(r['final_error'], 3)} | "
        f"{_fmt(r['max_error_last_20s'], 3)} | {_fmt(r['pwm_std'])} | {_fmt(r['max_depth'])} | "
        f"{r['end']} |"
        for name, by in rows.items()
        for label, r in by.items()
    ]
    notes = "\n".join(f"- {k}: {v}" for k, v in facts.items())
    return head + "\n".join(lines) + "\n\n" + notes + "\n"


def run_lane(a: argparse.Namespace) -> dict[str, Any]:
    """The lane (module docstring); returns the summary written to ``lane.json``."""
    from fuzzysmc.mavlink.manual import fly_manual
    from fuzzysmc.mavlink.outer import fly_outer
    from fuzzysmc.mavlink.session import ArduSubSession, StreamRates
    from fuzzysmc.reference import Reference
    from fuzzysmc.vehicles import load_vehicle

    out: Path = a.out
    out.mkdir(parents=True, exist_ok=True)
    vehicle = load_vehicle(a.vehicle)
    # a vehicle with a measured curve (ardusub_sitl's: SITL's own thrusters) is flown through its
    # exact inverse: SITL's dead zone edges are its code's, not uncertain as a real ESC's
    # requests rest on the dead zone's side of the holding thrust (--rest: down, SITL's vehicle
    # is buoyant), so that noise around the small holding thrust does not swing the PWM across it
    a.map = {"voltage": None if vehicle.curve == "linear" else vehicle.battery_voltage,
             "blend": 0.0, "rest": a.rest}  # fmt: skip
    facts: dict[str, Any] = {
        "sitl": os.path.relpath(a.sitl, REPO), "speedup": a.speedup, "home_alt_m": a.home_alt,
    }  # fmt: skip
    wall0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="sitl_lane_") as tmp, \
            sitl(a.sitl, a.parm, a.home_alt, a.speedup, Path(tmp)) as port:  # fmt: skip
        s = ArduSubSession(f"tcp:127.0.0.1:{port}", vehicle, density=a.density)
        s.open(wait=60.0)
        s.request_streams(StreamRates(a.pressure_rate, a.rate, a.rate))
        s.request_interval("SIM_STATE", a.rate)  # SITL's true state (the judge's depth)
        s.sim_surface = a.home_alt  # SITL's water surface is at its home altitude
        s.wait_origin()
        s.zero_depth()
        s.pump_until(lambda: math.isfinite(s.ekf_up), 30.0, "GLOBAL_POSITION_INT")
        s.arm(wait=60.0)
        s.set_mode("MANUAL")
        facts["armed_confirmed_at_boot_s"] = round(s.boot_time, 2)
        facts["pilot_gain"] = s.pilot_gain
        facts["surface_pressure_depth_m"] = round(s.depth, 4)
        facts["surface_ekf_relative_alt_m"] = round(s.ekf_up, 3)
        facts["surface_depth_noise_m"] = round(s.surface_noise, 4)
        facts["surface_true_depth_m"] = round(s.true_depth, 4)
        up = 0.5 * vehicle.thrust_limits[0]

        _say(s, f"armed in MANUAL; pilot gain {s.pilot_gain:g}; surface pressure depth "
                f"{s.depth:.3f} m, EKF relative_alt {s.ekf_up:.2f} m")  # fmt: skip
        if a.design is None:
            design = _excite_identify_design(a, s, vehicle, facts, up)
        else:
            design = a.design
            facts["design"] = f"given: {design}"
        # 4. fly the step with the design as written, through `fuzzysmc mavlink` on SITL's
        # second MAVLink port (this session watches on its own: SIM_STATE, EKF, motor outputs)
        with contextlib.suppress(Exception):
            s.disarm()
        _say(s, f"flying {design.name} through fuzzysmc mavlink on the {a.step:g} m step")
        ours = _fly_bridge(a, s, design, port + 2, "fsmc")
        _say(s, f"flight ended: {ours.reason} after {len(ours.log.rows)} rows")
        s.arm(wait=30.0)
        s.set_mode("MANUAL")
        fly_manual(s, _Surface(up), a.surface_time, a.rate, **a.map)

        if a.faults:  # a disarm, ALT_HOLD and back, a killed bridge: what the vehicle does
            with contextlib.suppress(Exception):
                s.disarm()
            _say(s, f"faults flight: {', '.join(f'{w} at {t:g} s' for t, w in FAULTS)}")
            fl = _fly_bridge(a, s, design, port + 2, "faults", FAULT_FLIGHT, FAULTS)
            facts["faults"] = _fault_facts(fl)
            _say(s, f"faults: {facts['faults']}")
            s.arm(wait=30.0)
            s.set_mode("MANUAL")
            fly_manual(s, _Surface(up), a.surface_time, a.rate, **a.map)

        # 5. ArduSub's ALT_HOLD on the same step
        alt = None
        if not a.no_alt_hold:
            s.arm(wait=30.0)
            s.set_mode("ALT_HOLD")
            _say(s, f"ALT_HOLD on the {a.step:g} m step; surface relative_alt {s.ekf_up:.2f} m")
            step = Reference("step", z_start=0.0, z_final=a.step)
            alt = fly_outer(s, step, a.duration, a.rate, None, a.abort_depth,
                            out / "alt_hold.csv")  # fmt: skip
            _say(s, f"ALT_HOLD ended: {alt.reason} after {len(alt.log.rows)} periods")
        with contextlib.suppress(Exception):
            s.set_mode("MANUAL")
            s.disarm()
        s.close()
    facts["wall_time_s"] = round(time.monotonic() - wall0, 1)
    facts["sim_time_s"] = round(s.boot_time, 1)
    return _report(a, facts, ours, alt)


class _Flown:
    """A flight through ``fuzzysmc mavlink``: the watching session's rows, the bridge's ones."""

    def __init__(self, reason: str, log: Any, bridge: list[dict[str, str]], t0: float) -> None:
        self.reason, self.log, self.bridge, self.t0 = reason, log, bridge, t0


FAULTS = ((25.0, "disarm"), (31.0, "arm"), (42.0, "ALT_HOLD"), (48.0, "MANUAL"), (62.0, "kill"))
"""The ``--faults`` flight's events (s after control starts): a disarm and the re-arm, a mode
change to ALT_HOLD and back to MANUAL, and the bridge killed (SIGKILL)."""
FAULT_FLIGHT = 72.0  # s: the faults flight's duration (ArduSub's 3 s hold and disarm seen)
AFTER_KILL = 8.0  # s watched after the bridge was killed


class _Faults:
    """Sends the fault events from this session (not the bridge's link) when their time comes,
    repeated each second until the vehicle's heartbeat shows them; records when they took."""

    def __init__(self, s: Any, events: Any) -> None:
        self.s, self.todo, self.took = s, list(events), []
        self.pending: tuple[float, str] | None = None
        self.next_send = -math.inf

    def step(self, t: float, proc: Any) -> None:
        from fuzzysmc.mavlink.session import ARDUSUB_MODE_NUMBERS as MODES

        s = self.s
        if self.pending is None and self.todo and t >= self.todo[0][0]:
            self.pending = self.todo.pop(0)
            self.next_send = -math.inf
        if self.pending is None:
            return
        what = self.pending[1]
        done = {"disarm": not s.armed, "arm": s.armed, "kill": proc.poll() is not None}
        if done.get(what, s.mode == MODES.get(what)):
            self.took.append((t, what))
            self.pending = None
            return
        if s.boot_time < self.next_send:
            return
        self.next_send = s.boot_time + 1.0
        if what == "kill":
            proc.kill()
        elif what in ("arm", "disarm"):
            s.conn.mav.command_long_send(s.system, s.component, 400, 0,
                                         1 if what == "arm" else 0, 0, 0, 0, 0, 0, 0)  # fmt: skip
        else:
            s.conn.mav.set_mode_send(s.system, 1, MODES[what])


def _fly_bridge(a: argparse.Namespace, s: Any, design: Path, port: int, name: str,
                duration: float | None = None, faults: Any = ()) -> _Flown:  # fmt: skip
    """``fuzzysmc mavlink DESIGN`` on ``port`` as the docs give it for ArduSub SITL, while this
    session only watches (rows of :data:`~fuzzysmc.mavlink.manual.FLIGHT_COLUMNS` at ``rate`` on
    the autopilot's clock, time from the bridge's control start)."""
    import csv

    from fuzzysmc.mavlink.manual import FlightLog, flight_row

    out: Path = a.out
    duration = a.duration if duration is None else duration
    fx = _Faults(s, faults)
    t_live = math.nan  # the boot time control started at, read from the bridge's events
    log, js, txt = (out / f"{name}_bridge{ext}" for ext in (".csv", ".json", ".txt"))
    cmd = [
        sys.executable, "-m", "fuzzysmc", "mavlink", str(design),
        "--connect", f"tcp:127.0.0.1:{port}", "--vehicle", a.vehicle,
        "--rate", f"{a.rate:g}", "--duration", f"{duration:g}", "--arm", "--set-mode", "MANUAL",
        "--max-depth", f"{a.abort_depth:g}", "--density", f"{a.density:g}",
        "--telemetry", f"{a.pressure_rate:g}", "--clock", "autopilot", "--speed", f"{a.speedup:g}",
        "--thrust-map", "curve", "--curve-blend", "0", f"--rest={a.rest}",
        "--log", str(log), "--json", str(js), "--force",
        *(["--estimator", "imu", "--imu-rate", f"{a.imu_rate:g}", *a.imu_args.split()]
          if a.fly_imu or a.estimator == "imu" else []),
    ]  # fmt: skip
    (out / f"{name}_bridge.cmd").write_text(" ".join(cmd[1:]) + "\n")
    rows = FlightLog()
    with open(txt, "w") as fh:
        proc = subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT)
        try:
            nxt, end = -math.inf, math.inf
            while s.boot_time < end:
                s.pump(0.02)
                if s.boot_time >= nxt:
                    rows.rows.append(flight_row(s, s.boot_time, math.nan, math.nan, math.nan, 0))
                    nxt = s.boot_time + 1.0 / a.rate
                if math.isnan(t_live) and "control starts" in txt.read_text():
                    t_live = s.boot_time
                if math.isfinite(t_live):
                    fx.step(s.boot_time - t_live, proc)
                if proc.poll() is not None and math.isinf(end):
                    end = s.boot_time + (AFTER_KILL if faults else 0.0)
        finally:
            if proc.poll() is None:
                proc.kill()
            proc.wait()
    summary = json.loads(js.read_text()) if js.is_file() else {}
    t0 = summary.get("clock_start") or t_live
    last = t0 + duration + (AFTER_KILL if fx.took else 0.0)
    rows.rows = [(r[0] - t0, *r[1:]) for r in rows.rows if t0 <= r[0] <= last]
    (out / f"{name}.csv").write_text(rows.to_csv())
    bridge = list(csv.DictReader(log.read_text().splitlines())) if log.is_file() else []
    if proc.returncode != 0 and not faults:
        raise RuntimeError(f"fuzzysmc mavlink exited {proc.returncode}:\n{txt.read_text()[-3000:]}")
    flown = _Flown(summary.get("reason", "killed" if faults else "?"), rows, bridge, t0)
    flown.took = [(round(t + t_live - t0, 3), w) for t, w in fx.took]  # type: ignore[attr-defined]
    return flown


def _say(s: Any, text: str) -> None:
    print(f"[{s.boot_time:8.2f} s] {text}", file=sys.stderr, flush=True)


def _excite_identify_design(a: argparse.Namespace, s: Any, vehicle: Any, facts: dict[str, Any],
                            up: float) -> Path:  # fmt: skip
    """Steps 1-3: the closed-loop excitation, identify, design; the design's path."""
    from fuzzysmc.identify.closed_loop import ClosedLoopExcitation
    from fuzzysmc.mavlink.manual import ClosedLoopThrust, fly_manual
    from fuzzysmc.vehicles import load_vehicle

    out: Path = a.out
    # 1. excite (closed loop), logged as a tlog
    _say(s, f"excitation: {a.excite_duration:g} s around {a.excite_depth:g} m")
    plan = ClosedLoopExcitation(vehicle, depth=a.excite_depth, duration=a.excite_duration,
                                bit=a.excite_bit, seed=a.seed)  # fmt: skip
    s.record(out / "excite.tlog")
    ex = fly_manual(s, ClosedLoopThrust(plan), plan.duration, a.rate, a.abort_depth,
                    out / "excite.csv", **a.map)  # fmt: skip
    s.record(None)
    facts["excite_end"] = ex.reason
    facts["excite_depth_range_m"] = [round(min(ex.log.column("depth")), 3),
                                     round(max(ex.log.column("depth")), 3)]  # fmt: skip
    fly_manual(s, _Surface(up), a.surface_time, a.rate, **a.map)

    # 2. identify, 3. design at the rate it flies
    ident = out / "identified.toml"
    text, fixed = _identify(s, out / "excite.tlog", a.vehicle, vehicle, ident, out, a.density)
    (out / "identify.txt").write_text(text)
    facts["identify_fixed_at_prior"] = fixed or "none"
    design = out / "design.toml"
    (out / "design.txt").write_text(
        _fuzzysmc(
            s,
            "design",
            str(ident),
            "--step",
            f"{a.step:g}",
            "--controller",
            a.controller,
            "--rate",
            f"{a.rate:g}",
            "--sensor-rate",
            f"{a.pressure_rate:g}",
            "--estimator",
            a.estimator,
            "--sensor-noise",
            f"{max(float(facts['surface_depth_noise_m']), 0.005):g}",
            "--pilot-gain",
            f"{s.pilot_gain:g}",
            "--command-noise",
            f"{a.command_noise:g}",
            "--shape-speed",
            f"{a.shape_speed:g}",
            "--out",
            str(design),
            "--force",
        )  # fmt: skip
    )
    idv = load_vehicle(ident)
    facts["identified"] = {"mass_kg": round(idv.mass, 3), "d_l": round(idv.d_l, 3),
                           "d_q": round(idv.d_q, 3),
                           "net_weight_N": round(idv.net_weight, 3)}  # fmt: skip
    _say(s, f"identified {facts['identified']}; designed {design}")
    return design


def _fault_facts(f: Any) -> list[dict[str, Any]]:
    """What each fault event did, from the watched rows (time from control start): the vehicle
    neutral after a disarm, in ArduSub's hands after ALT_HOLD, after the kill ArduSub's hold and
    disarm; on each resume (arm, MANUAL) the largest PWM step from 1500 µs in the first 0.3 s (the
    resumed command itself) and the first second (the re-based step's descent), and the true
    depth's excursion over the next 10 s."""
    import numpy as np

    t = np.asarray(f.log.column("time"))
    pwm, armed = np.asarray(f.log.column("pwm")), np.asarray(f.log.column("armed"))
    z = np.asarray(f.log.column("true_depth"))
    out = []
    for te, what in f.took:
        row: dict[str, Any] = {"event": what, "at_s": te}
        before = (t >= te - 2.0) & (t < te)
        row["pwm_before_us"] = round(float(np.nanmean(pwm[before])), 1) if before.any() else None
        if what in ("disarm", "kill", "ALT_HOLD"):
            win = (t >= te + (4.0 if what == "kill" else 1.0)) & (t <= te + 5.0)
            row["pwm_after_us"] = [round(float(np.nanmin(pwm[win])), 1),
                                   round(float(np.nanmax(pwm[win])), 1)] if win.any() else None  # fmt: skip
            row["armed_after"] = bool(armed[win].any()) if win.any() else None
            if what == "kill":
                off = t[(t > te) & (armed < 0.5)]
                row["disarmed_after_s"] = round(float(off[0] - te), 2) if off.size else None
        else:
            first = (t >= te) & (t <= te + 1.0)
            start = (t >= te) & (t <= te + 0.3)
            row["max_pwm_step_first_0.3s_us"] = (round(float(np.nanmax(np.abs(pwm[start] - 1500.0))), 1)
                                                 if start.any() else None)  # fmt: skip
            ten = (t >= te) & (t <= te + 10.0)
            row["max_pwm_step_first_s_us"] = (round(float(np.nanmax(np.abs(pwm[first] - 1500.0))), 1)
                                              if first.any() else None)  # fmt: skip
            row["true_depth_excursion_10s_m"] = (round(float(np.nanmax(np.abs(z[ten] - z[ten][0]))), 3)
                                                 if ten.any() else None)  # fmt: skip
        out.append(row)
    return out


DEPTHS = {"true": "true_depth", "EKF": "ekf_depth", "pressure": "depth"}
"""The depths each flight is judged on: SITL's true depth (SIM_STATE) and SITL's EKF depth
(``relative_alt``), each zeroed where the flight starts at rest at the surface as the pressure
depth is (the vehicle floats with its centre about 0.17 m below SITL's home altitude), and the
pressure depth the controller flies on (its centred ``--smooth`` average)."""


def _judge(a: argparse.Namespace, log: Any, end: str) -> dict[str, dict[str, float | str]]:
    """One flight judged on each of :data:`DEPTHS` (the same times, the same first thrust)."""
    import numpy as np

    from fuzzysmc.mavlink.judge import judge_step

    t, pwm = log.column("time"), log.column("pwm")
    res: dict[str, dict[str, float | str]] = {}
    for label, col in DEPTHS.items():
        z = log.column(col)
        if len(t) < 2 or not any(math.isfinite(x) for x in z):
            res[label] = {k: math.nan for k in _KEYS} | {"end": end}
            continue
        if label != "pressure":  # zeroed where the flight starts, as the pressure depth is
            z0 = next(x for x in z if math.isfinite(x))
            z = [x - z0 for x in z]
        if label == "pressure":
            z = _smooth(t, z, a.smooth)
        r = judge_step(t, z, pwm, a.step, t_first_thrust=_first_thrust(t, pwm))
        ta, za = np.asarray(t), np.asarray(z)
        last = ta >= ta[-1] - 20.0
        r["max_error_last_20s"] = float(np.max(np.abs(za[last] - a.step)))
        res[label] = {**r, "end": end}
    return res


def _report(a: argparse.Namespace, facts: dict[str, Any], ours: Any, alt: Any) -> dict[str, Any]:
    """Judge both flights, write the table, the JSON and the figure; the summary."""
    out: Path = a.out
    flights = {"fuzzysmc (identified, designed)": ours, "ALT_HOLD": alt}
    flights = {k: f for k, f in flights.items() if f is not None}
    rows = {name: _judge(a, f.log, f.reason) for name, f in flights.items()}
    facts["judged_on"] = (f"true depth (SIM_STATE), SITL's EKF depth (zeroed at the start), "
                          f"pressure depth (centred {a.smooth:g} s average)")  # fmt: skip
    facts["step_reached"] = {k: r["true"]["max_depth"] >= 0.95 * a.step for k, r in rows.items()}
    facts["within_5cm_last_20s_true"] = {
        k: r["true"]["max_error_last_20s"] <= 0.05 for k, r in rows.items()
    }
    _figure(out / "lane.png", {k.split(" ")[0]: f for k, f in flights.items()}, a.step)
    (out / "lane.md").write_text(
        f"# ArduSub SITL lane: {a.step:g} m step, {a.duration:g} s\n\n" + _table(rows, facts)
    )
    summary = {"flights": rows, "facts": facts}
    (out / "lane.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--sitl", type=Path, default=None,
                   help="ArduSub SITL binary (default: ../shared/ardusub-sitl/bin/ardusub)")  # fmt: skip
    p.add_argument("--parm", type=Path, default=None,
                   help="default parameter file (default: sub-6dof.parm beside the binary)")  # fmt: skip
    p.add_argument("--home-alt", type=float, default=584.0, help="home altitude (m, SITL's 584)")
    p.add_argument("--speedup", type=float, default=10.0, help="SITL --speedup (default: 10)")
    p.add_argument("--vehicle", default="ardusub_sitl",
                   help="the vehicle file (the prior; default: SITL's simulated thrusters)")  # fmt: skip
    p.add_argument("--step", type=float, default=5.0, help="step depth (m)")
    p.add_argument("--duration", type=float, default=90.0, help="each step flight (s)")
    p.add_argument("--rate", type=float, default=20.0, help="control and stream rate (Hz)")
    p.add_argument("--excite-depth", type=float, default=3.5, help="excitation hold depth (m)")
    p.add_argument("--excite-duration", type=float, default=60.0, help="excitation (s)")
    p.add_argument("--excite-bit", type=float, default=0.5, help="PRBS bit (s)")
    p.add_argument("--surface-time", type=float, default=25.0, help="surfacing between flights")
    p.add_argument("--abort-depth", type=float, default=15.0, help="stop a flight below (m)")
    p.add_argument("--seed", type=int, default=0, help="PRBS seed")
    p.add_argument("--pressure-rate", type=float, default=10.0,
                   help="SCALED_PRESSURE2 rate (Hz; SITL's barometer updates at 10 Hz)")  # fmt: skip
    p.add_argument("--density", type=float, default=SITL_WATER,
                   help="water density of the pressure depth (kg/m^3; default: SITL's 1024)")  # fmt: skip
    p.add_argument("--estimator", default="model", choices=("model", "kalman", "difference", "imu"),
                   help="fuzzysmc design --estimator: the heave-rate estimator designed for and "
                   "flown (default: model; imu: flown by fuzzysmc mavlink --estimator imu)")  # fmt: skip
    p.add_argument("--fly-imu", action="store_true",
                   help="fly with fuzzysmc mavlink --estimator imu (the IMU + pressure filter)")  # fmt: skip
    p.add_argument("--imu-rate", type=float, default=50.0,
                   help="with --fly-imu: the IMU stream's rate (Hz; default 50)")  # fmt: skip
    p.add_argument("--imu-args", default="",
                   help="with --fly-imu: more fuzzysmc mavlink --imu-* options, one string")  # fmt: skip
    p.add_argument("--smooth", type=float, default=1.0,
                   help="judge the depth's centred moving average over this window (s; SITL's "
                   "pressure depth has about 8 cm of noise; 0: raw)")  # fmt: skip
    p.add_argument("--design", type=Path, default=None,
                   help="fly this scenario instead of excite -> identify -> design")  # fmt: skip
    p.add_argument("--controller", default="smc",
                   choices=("smc", "fsmc_slope", "fsmc_intercept", "fsmc_gain", "fsmc_all"),
                   help="fuzzysmc design --controller (default: smc)")  # fmt: skip
    p.add_argument("--faults", action="store_true",
                   help="fly the design once more with a disarm, ALT_HOLD and back, and the "
                   "bridge killed (lane.json's faults)")  # fmt: skip
    p.add_argument("--no-alt-hold", action="store_true",
                   help="skip ArduSub's ALT_HOLD flight (a quicker check of ours)")  # fmt: skip
    p.add_argument("--shape-speed", type=float, default=0.9,
                   help="fuzzysmc design --shape-speed (default 0.9)")  # fmt: skip
    p.add_argument("--command-noise", type=float, default=0.5,
                   help="fuzzysmc design --command-noise (N; default 0.5)")  # fmt: skip
    p.add_argument("--rest", type=int, default=1, choices=(-1, 0, 1),
                   help="side of the thrusters' dead zone a small request rests on (+1 down: "
                   "SITL's vehicle is buoyant; 0: the exact inverse)")  # fmt: skip
    a = p.parse_args(argv)
    a.sitl = a.sitl if a.sitl is not None else default_sitl()
    a.parm = a.parm if a.parm is not None else a.sitl.parent / "sub-6dof.parm"
    for what, path in (("--sitl", a.sitl), ("--parm", a.parm)):
        if not path.is_file():
            print(f"error: {what}: no such file {path}", file=sys.stderr)
            return 2
    for name in ("speedup", "duration", "rate", "excite_duration", "surface_time", "pressure_rate",
                 "density", "command_noise", "shape_speed"):  # fmt: skip
        v = getattr(a, name)
        if not (math.isfinite(v) and v > 0):
            print(f"error: --{name.replace('_', '-')}: must be finite and > 0, got {v}",
                  file=sys.stderr)  # fmt: skip
            return 2
    try:
        summary = run_lane(a)
    except (_Stop, KeyboardInterrupt) as exc:
        print(f"error: stopped ({exc}); SITL killed", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001  the lane reports which step failed, SITL is gone
        print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    print((a.out / "lane.md").read_text(), end="")
    print(f"wall time {summary['facts']['wall_time_s']} s at --speedup {a.speedup:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
