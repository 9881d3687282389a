"""One C controller (``fsmc_sim_ctrl_init`` / ``_reset`` / ``_step``) or estimator
(``fsmc_sim_est_init`` / ``_reset`` / ``_step``) stepped by its caller.

:class:`EstimatorState` owns a ``fsmc_est_t`` built as ``fsmc_sim_batch`` builds its estimator: its
steps give, bit for bit, the estimates of a batch over the same readings and commands.

:class:`ControllerState` owns a ``fsmc_sim_ctrl_state_t`` (allocated here, its layout checked on
loading like every boundary struct) and the configuration it points to (the FIS structs must
outlive the state). Its steps run the dispatcher of ``fsmc_sim_batch`` and
``fsmc_sim_ctrl_replay``: ``n`` steps after a reset equal the ``n`` rows of
:func:`~fuzzysmc.native.controller_replay` over the same inputs, bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .layout import leaf_fields
from .loader import CLib, load_library
from .structs import ControllerConfig, fill_estimator

__all__ = ["ControllerState", "EstimatorState"]


class ControllerState:
    """A C controller of any kind the runtime implements, stepped once per control period.

    Parameters
    ----------
    controller
        The controller mapping of :func:`~fuzzysmc.native.run_batch` (``kind``, gains, FIS
        descriptions; :func:`fuzzysmc.cstructs.controller_config` gives it from a scenario).
    dt
        Control period (s) of the discrete-time controllers (PID and the baselines integrate
        with it).
    lib
        The library (default: :func:`~fuzzysmc.native.load_library`).

    Raises
    ------
    ValueError
        A configuration the runtime rejects (``fsmc_sim_ctrl_init`` returns ``FSMC_ERR_CONFIG``).
    CBackendUnavailable
        No loadable library.

    Attributes
    ----------
    kind : str
        The controller kind (a ``fsmc_ctrl_kind_t`` name).
    input_names : tuple of str
        The fields of ``fsmc_ctrl_in_t`` (``fsmc/ctrl.h``), the parameters of :meth:`step`:
        ``t`` s, ``z`` m, ``w`` m/s, ``z_d`` m, ``zd_dot`` m/s, ``zd_ddot`` m/s².
    signal_names : tuple of str
        Keys of a step's signals: the fields of ``fsmc_ctrl_out_t`` (``fsmc/ctrl.h``; ``u``
        first, N), NaN for the signals the kind does not have.
    """

    def __init__(self, controller: Mapping[str, object], dt: float, lib: CLib | None = None):
        clib = lib if lib is not None else load_library()
        self.clib = clib
        self.config = ControllerConfig(clib, controller, float(dt))  # keeps the FIS alive
        ffi = clib.ffi
        self._state: Any = ffi.new("fsmc_sim_ctrl_state_t *")
        self._in: Any = ffi.new("fsmc_ctrl_in_t *")
        self._out: Any = ffi.new("fsmc_ctrl_out_t *")
        self._status = clib.enums["fsmc_status_t"]
        code = int(clib.lib.fsmc_sim_ctrl_init(self._state, self.config.cfg))
        if code == self._status["err_config"]:
            raise ValueError("controller rejected by the C runtime (fsmc_sim_ctrl_init)")
        if code != self._status["ok"]:
            raise RuntimeError(f"fsmc_sim_ctrl_init failed: {clib.status_text(code)}")
        kinds = {v: k for k, v in clib.enums["fsmc_ctrl_kind_t"].items()}
        self.kind: str = kinds[int(self.config.cfg.kind)]
        self.input_names: tuple[str, ...] = tuple(leaf_fields(ffi, "fsmc_ctrl_in_t"))
        self.signal_names: tuple[str, ...] = tuple(leaf_fields(ffi, "fsmc_ctrl_out_t"))
        self._step = clib.lib.fsmc_sim_ctrl_step

    def reset(self) -> None:
        """Forget the integrators, gates and first-step flags (``fsmc_sim_ctrl_reset``)."""
        self.clib.lib.fsmc_sim_ctrl_reset(self._state)

    def step(
        self, t: float, z: float, w: float, z_d: float, zd_dot: float, zd_ddot: float
    ) -> tuple[dict[str, float], int]:
        """One step: the signals (:attr:`signal_names`) and the ``fsmc_status_t`` code.

        Parameters
        ----------
        t
            Time (s).
        z, w
            Measured depth (m) and heave rate (m/s), positive down.
        z_d, zd_dot, zd_ddot
            Reference depth (m) and its derivatives (m/s, m/s²).

        Returns
        -------
        signals, status
            ``status`` is ``FSMC_OK`` (0) or ``FSMC_ERR_NONFINITE`` for a rejected step (a
            non-finite input or command: ``u = 0``, ``nonfinite = 1``, the state unchanged).
        """
        inp, out = self._in, self._out
        for name, value in zip(self.input_names, (t, z, w, z_d, zd_dot, zd_ddot), strict=True):
            setattr(inp, name, float(value))
        code = int(self._step(self._state, inp, out))
        if code not in (self._status["ok"], self._status["err_nonfinite"]):
            raise RuntimeError(f"fsmc_sim_ctrl_step failed: {self.clib.status_text(code)}")
        return {name: float(getattr(out, name)) for name in self.signal_names}, code


class EstimatorState:
    """A C estimator of any kind the runtime implements, stepped once per control period.

    Parameters
    ----------
    estimator
        The estimator mapping of :func:`~fuzzysmc.native.run_batch` (``kind`` and the parameters
        :attr:`CLib.est_params`; :func:`fuzzysmc.cstructs.estimator_config` gives it from a
        scenario), not ``None`` nor kind ``"none"``.
    dt
        Control period (s): the configuration's one period, as in ``fsmc_sim_batch``.
    lib
        The library (default: :func:`~fuzzysmc.native.load_library`).

    Raises
    ------
    ValueError
        A configuration the runtime rejects (``fsmc_sim_est_init`` returns ``FSMC_ERR_CONFIG``).
    CBackendUnavailable
        No loadable library.

    Attributes
    ----------
    kind : str
        The estimator kind (a ``fsmc_est_kind_t`` name).
    output_names : tuple of str
        Keys of a step's outputs: the fields of ``fsmc_est_out_t`` (``z_hat`` m, ``w_hat`` m/s,
        ``innovation`` m, ``nis``, ``x2`` m/s², ``w_std`` m/s; NaN where the kind has none).
    """

    def __init__(self, estimator: Mapping[str, object], dt: float, lib: CLib | None = None):
        clib = lib if lib is not None else load_library()
        self.clib = clib
        ffi = clib.ffi
        self._cfg: Any = ffi.new("fsmc_sim_ctrl_cfg_t *")  # only dt and est are read
        self._cfg.dt = float(dt)
        fill_estimator(clib, self._cfg.est, estimator)
        self._state: Any = ffi.new("fsmc_est_t *")
        self._out: Any = ffi.new("fsmc_est_out_t *")
        self._status = clib.enums["fsmc_status_t"]
        code = int(clib.lib.fsmc_sim_est_init(self._state, self._cfg))
        if code == self._status["err_config"]:
            raise ValueError("estimator rejected by the C runtime (fsmc_sim_est_init)")
        if code != self._status["ok"]:
            raise RuntimeError(f"fsmc_sim_est_init failed: {clib.status_text(code)}")
        kinds = {v: k for k, v in clib.enums["fsmc_est_kind_t"].items()}
        self.kind: str = kinds[int(self._cfg.est.kind)]
        self.output_names: tuple[str, ...] = tuple(
            name for name, _ in ffi.typeof("fsmc_est_out_t").fields
        )
        self._step = clib.lib.fsmc_sim_est_step

    def reset(self) -> None:
        """Forget the state: the next step initialises from its reading (``fsmc_sim_est_reset``)."""
        self.clib.lib.fsmc_sim_est_reset(self._state)

    def step(self, y: float, fresh: bool, u: float) -> tuple[dict[str, float], int]:
        """One control period: the outputs (:attr:`output_names`) and the ``fsmc_status_t`` code.

        Parameters
        ----------
        y
            The latest (held) depth reading (m, positive down).
        fresh
            ``y`` is a new sample.
        u
            The saturated thrust command of the previous period (N; 0 at the first call).

        Returns
        -------
        outputs, status
            ``status`` is ``FSMC_OK`` or ``FSMC_ERR_NONFINITE`` (a non-finite reading or command,
            with the safe output of ``fsmc/estimators.h``).
        """
        out = self._out
        code = int(self._step(self._state, float(y), 1 if fresh else 0, float(u), out))
        if code not in (self._status["ok"], self._status["err_nonfinite"]):
            raise RuntimeError(f"fsmc_sim_est_step failed: {self.clib.status_text(code)}")
        return {name: float(getattr(out, name)) for name in self.output_names}, code
