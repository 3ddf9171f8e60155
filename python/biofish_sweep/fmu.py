"""One BioFish.fmu instance that runs sweep points one after another.

The instance is created once (fmi2Instantiate) and reset (fmi2Reset) between
points, as FMPy's parameter-variation example does per partition. A point sets
its parameters, initializes, and steps at the FMU's internal step ``dt`` (so the
maneuver's setpoints change every internal step), recording every output the
case keeps and the metrics need. A failed call (fmi2Discard for a diverged step,
fmi2Error for a rejected parameter) ends the point with the FMU's own log
messages as its error (a step that returns fmi2Warning, e.g. a mission script
the FMU disabled, goes on, its messages kept in the row's ``warnings``); a point that runs past its time limit ends with
``timeout``. Either way the instance is reset, or made anew when it cannot be.
"""

from __future__ import annotations

import shutil
import tempfile
import time
from typing import Any, Mapping

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from . import metrics
from .maneuvers import Maneuver

#: The status column of a result row.
STATUSES = ("ok", "error", "timeout")
#: The FMU's log categories a point records: warnings go to the row's `warnings`,
#: failures into its `error`.
LOG_CATEGORIES = ("logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal")


class PointTimeout(Exception):
    """The point ran past its time limit."""


class FmuRunner:
    """Holds one instance of the FMU at `fmu_path` (extracted to a temporary folder)."""

    def __init__(self, fmu_path: str) -> None:
        self.fmu_path = fmu_path
        self.unzipdir = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="biofish-sweep-"))
        self.md = read_model_description(fmu_path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.messages: list[str] = []
        self.callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.slave: FMU2Slave | None = None
        self.dirty = False
        self._new_instance()

    def _log(self, env: Any, name: Any, status: int, category: bytes, message: bytes) -> None:
        if status >= 1:  # fmi2Warning and worse; the FMU's informational lines are dropped
            self.messages.append(message.decode(errors="replace"))

    def _new_instance(self) -> None:
        if self.slave is not None:
            self.slave.freeInstance()
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="sweep",
        )
        self.slave.instantiate(callbacks=self.callbacks, loggingOn=True)
        self._log_categories()
        self.dirty = False

    def _log_categories(self) -> None:
        # Warnings (e.g. a mission script disabled) and failures, not the script's events.
        assert self.slave is not None
        self.slave.setDebugLogging(True, list(LOG_CATEGORIES))

    def close(self) -> None:
        """Frees the instance and removes the extracted FMU."""
        if self.slave is not None:
            self.slave.freeInstance()
            self.slave = None
        shutil.rmtree(self.unzipdir, ignore_errors=True)

    def _fresh(self) -> FMU2Slave:
        if self.dirty:
            try:
                assert self.slave is not None
                self.slave.reset()
                self._log_categories()
            except Exception:
                self._new_instance()
        self.dirty = True
        assert self.slave is not None
        return self.slave

    def _set(self, slave: FMU2Slave, name: str, value: Any) -> None:
        v = self.vars.get(name)
        if v is None:
            raise ValueError(f"parameter {name!r} is not a variable of {self.md.modelName}")
        if v.type == "Real":
            slave.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            if float(value) != int(value):
                raise ValueError(f"parameter {name} = {value!r} must be an integer")
            slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            slave.setBoolean([v.valueReference], [bool(value)])
        else:
            slave.setString([v.valueReference], [str(value)])

    def run(self, payload: Mapping[str, Any]) -> dict[str, Any]:
        """Runs one point (see `runner.payload`) and returns its result row."""
        case = payload["case"]
        params: dict[str, Any] = dict(payload["parameters"])
        row: dict[str, Any] = {"key": payload["key"], "status": "ok", "error": "", "warnings": ""}
        started = time.perf_counter()
        cpu = time.process_time()
        self.messages.clear()
        try:
            series = self._simulate(case, params, started + float(payload["timeout"]))
            row.update(evaluate(case, series, params, self.vars))
            for name in case["outputs"]:
                row[f"series.{name}"] = series[name].tolist()
            row["series.t"] = series["t"].tolist()
            row["warnings"] = "; ".join(m for m in self.messages if m)[:4000]
        except PointTimeout as e:
            row.update(status="timeout", error=str(e))
        except (FMICallException, ValueError, KeyError) as e:
            log = "; ".join(m for m in self.messages if m)
            row.update(status="error", error=f"{e}{': ' + log if log else ''}")
        row["seconds"] = time.perf_counter() - started
        row["cpu_seconds"] = time.process_time() - cpu
        return row

    def _simulate(self, case: Mapping[str, Any], params: dict[str, Any], deadline: float) -> dict[str, np.ndarray[Any, Any]]:
        slave = self._fresh()
        stop = float(case["stop_time"])
        dt = float(params.get("dt", self.vars["dt"].start))
        servo = float(params.get("servo_frequency", self.vars["servo_frequency"].start))
        maneuver = None if case["maneuver"] is None else Maneuver(**case["maneuver"])
        slave.setupExperiment(startTime=0.0, stopTime=stop)
        for name, value in params.items():
            self._set(slave, name, value)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        names = list(dict.fromkeys(metrics.NEEDED + list(case["outputs"])))
        for n in names:
            if n not in self.vars:
                raise ValueError(f"output {n!r} is not a variable of {self.md.modelName}")
        reals = [self.vars[n].valueReference for n in names if self.vars[n].type == "Real"]
        real_names = [n for n in names if self.vars[n].type == "Real"]
        ints = [self.vars[n].valueReference for n in names if self.vars[n].type != "Real"]
        int_names = [n for n in names if self.vars[n].type != "Real"]
        joints = [self.vars[f"joint_angle[{i}]"].valueReference for i in range(1, 7)]
        steps = max(1, round(stop / dt))
        data = np.empty((steps + 1, len(names)))
        times = np.empty(steps + 1)

        def sample(k: int, t: float) -> None:
            times[k] = t
            data[k, : len(reals)] = slave.getReal(reals)
            if ints:
                data[k, len(reals) :] = slave.getInteger(ints)

        sample(0, 0.0)
        for k in range(steps):
            t = k * dt
            # Whole steps of dt; only a stop time that is not a multiple of dt shortens the last.
            h = stop - t if k == steps - 1 and abs(stop - t - dt) > 1e-9 * dt else dt
            if maneuver is not None:
                slave.setReal(joints, maneuver.setpoints(t, h, servo))
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            sample(k + 1, t + h)
            if time.perf_counter() > deadline:
                raise PointTimeout(f"timeout: still at t = {t + h:.4g} s of {stop:.4g} s when the point's time limit ran out")
        out = {"t": times}
        for i, n in enumerate(real_names + int_names):
            out[n] = data[:, i]
        return out


def evaluate(case: Mapping[str, Any], series: Mapping[str, Any], params: Mapping[str, Any], variables: Mapping[str, Any]) -> dict[str, float]:
    """The case's metrics from a run's series (a metric that cannot be computed
    raises ValueError, which fails the point with its message)."""
    mass = float(params.get("mass", variables["mass"].start))
    return {f"metric.{name}": metrics.compute(spec["kind"], spec, series, mass) for name, spec in case["metrics"].items()}
