"""The outcome of one closed-loop run: sampled traces, logged controller signals and metadata."""

from __future__ import annotations

import io
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

__all__ = ["TRACE_NAMES", "Result", "RunStatus"]

RunStatus = Literal["ok", "diverged"]

#: Traces every Result holds, sampled at the control instants ``t_k = k dt``:
#: ``z`` (m), ``w`` (m/s), ``z_d`` (m), ``zd_dot`` (m/s), ``u_cmd`` (controller output, N), ``u_sat``
#: (after rate limit and saturation, N), ``u_applied`` (after the lag, N), ``d`` (disturbance, N).
TRACE_NAMES: tuple[str, ...] = ("z", "w", "z_d", "zd_dot", "u_cmd", "u_sat", "u_applied", "d")


@dataclass(frozen=True)
class Result:
    """A simulated run.

    Attributes
    ----------
    time
        Control instants (s), shape ``(n,)``; after a divergence only the valid samples are kept.
    traces
        ``TRACE_NAMES`` → arrays of shape ``(n,)``.
    signals
        Controller signals (``s``, ``s_nom``, ``lam``, ``gamma``, ``k``, ``u_eq``, ``u_sw``, ...).
    status
        ``"ok"`` or ``"diverged"``.
    dt
        Control period (s).
    phi
        Boundary-layer thickness of the controller (m/s), for the reaching metrics.
    ref_scale, ref_is_step, z_final, z_start
        The manoeuvre's size (m), whether it is a step, and its final and initial depths (m; NaN for
        a sinusoid).
    meta
        JSON-serialisable metadata: ``seed``, ``scenario`` (name), ``backend``, ``controller``...
    """

    time: FloatArray
    traces: dict[str, FloatArray]
    signals: dict[str, FloatArray]
    status: RunStatus
    dt: float
    phi: float
    ref_scale: float
    ref_is_step: bool
    z_final: float
    z_start: float
    meta: dict[str, Any] = field(default_factory=dict)

    def __getattr__(self, name: str) -> FloatArray:
        # Convenience: result.z, result.s, ... (only called when normal lookup fails).
        traces = object.__getattribute__(self, "traces")
        if name in traces:
            return traces[name]  # type: ignore[no-any-return]
        signals = object.__getattribute__(self, "signals")
        if name in signals:
            return signals[name]  # type: ignore[no-any-return]
        raise AttributeError(name)

    @property
    def error(self) -> FloatArray:
        """Depth tracking error ``z - z_d`` (m); positive means too deep."""
        out: FloatArray = self.traces["z"] - self.traces["z_d"]
        return out

    @property
    def n(self) -> int:
        """Number of valid samples."""
        return int(self.time.shape[0])

    def to_npz_bytes(self) -> bytes:
        """Serialise to the bytes of an ``.npz`` archive (traces, signals, scalars, JSON meta)."""
        arrays: dict[str, Any] = {"time": self.time}
        for k, v in self.traces.items():
            arrays[f"trace_{k}"] = v
        for k, v in self.signals.items():
            arrays[f"signal_{k}"] = v
        scalars = {
            "status": self.status,
            "dt": self.dt,
            "phi": self.phi,
            "ref_scale": self.ref_scale,
            "ref_is_step": self.ref_is_step,
            "z_final": self.z_final,
            "z_start": self.z_start,
        }
        arrays["scalars_json"] = np.array(json.dumps(scalars))
        arrays["meta_json"] = np.array(json.dumps(self.meta, default=_json_default))
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        return buf.getvalue()

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an ``.npz`` file atomically (temporary file, then rename)."""
        target = Path(path)
        data = self.to_npz_bytes()
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return target

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Result:
        """Read a Result written by :meth:`save`."""
        with np.load(Path(path), allow_pickle=False) as npz:
            traces = {k[6:]: npz[k] for k in npz.files if k.startswith("trace_")}
            signals = {k[7:]: npz[k] for k in npz.files if k.startswith("signal_")}
            scalars = json.loads(str(npz["scalars_json"]))
            meta = json.loads(str(npz["meta_json"]))
            time = npz["time"]
        return cls(
            time=time,
            traces=traces,
            signals=signals,
            status=scalars["status"],
            dt=float(scalars["dt"]),
            phi=float(scalars["phi"]),
            ref_scale=float(scalars["ref_scale"]),
            ref_is_step=bool(scalars["ref_is_step"]),
            z_final=float(scalars["z_final"]),
            z_start=float(scalars["z_start"]),
            meta=meta,
        )


def _json_default(obj: object) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
