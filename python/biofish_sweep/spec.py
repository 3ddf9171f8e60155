"""Sweep specifications (TOML) and the points they expand to.

A sweep file has the swept parameters (``[grid]``: a full factorial; or
``[samples]``: random or Latin-hypercube samples with a seed) and one or more
*cases*. A case is a spine input (``[maneuver]`` with a name and options, or
``[mission]`` with a script), a ``stop_time``, fixed FMU ``[parameters]``, the
``outputs`` whose time series are kept and the ``[metrics]``. Top-level case keys
are the defaults of every ``[[case]]``; without ``[[case]]`` the file is one case
named ``main``. See python/README.md for the format and examples/sweeps/.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import pathlib
import tomllib
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from .maneuvers import Maneuver
from .metrics import KINDS

CASE_KEYS = {"name", "stop_time", "maneuver", "mission", "parameters", "outputs", "metrics", "timeout"}
TOP_KEYS = CASE_KEYS - {"name"} | {"sweep", "grid", "samples", "case"}


class SpecError(ValueError):
    """A sweep file that cannot be run: the message names the key and the problem."""


@dataclass(frozen=True)
class Case:
    """One spine input with its run settings."""

    name: str
    stop_time: float
    maneuver: Maneuver | None
    mission: str | None
    parameters: Mapping[str, Any]
    outputs: tuple[str, ...]
    metrics: Mapping[str, Mapping[str, Any]]
    timeout: float

    def as_dict(self) -> dict[str, Any]:
        """Everything that defines the case's runs (hashed into each point's key)."""
        return {
            "name": self.name,
            "stop_time": self.stop_time,
            "maneuver": None if self.maneuver is None else self.maneuver.__dict__,
            "mission": self.mission,
            "parameters": dict(self.parameters),
            "outputs": list(self.outputs),
            "metrics": {k: dict(v) for k, v in self.metrics.items()},
        }


@dataclass(frozen=True)
class Point:
    """One run: a case and the swept parameter values. ``key`` identifies it."""

    case: Case
    values: Mapping[str, float | int]
    index: int
    key: str = field(default="")

    def parameters(self) -> dict[str, Any]:
        """The FMU parameters of the run: the maneuver's initial speed, the case's
        fixed parameters, then the swept values (later ones win)."""
        p: dict[str, Any] = {}
        if self.case.maneuver is not None:
            p["initial_speed"] = self.case.maneuver.initial_speed()
        if self.case.mission is not None:
            p["mission_script"] = self.case.mission
        p.update(self.case.parameters)
        p.update(self.values)
        return p


def point_key(case: Case, values: Mapping[str, Any]) -> str:
    """sha256 (first 16 hex digits) of the case definition and the point's values."""
    blob = json.dumps({"case": case.as_dict(), "values": dict(values)}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Sweep:
    """A parsed sweep file."""

    name: str
    cases: tuple[Case, ...]
    samples: tuple[dict[str, float | int], ...]
    source: pathlib.Path | None = None

    def points(self) -> list[Point]:
        """Every (case, sample) pair, cases outermost."""
        out: list[Point] = []
        for case in self.cases:
            for v in self.samples:
                out.append(Point(case=case, values=v, index=len(out), key=point_key(case, v)))
        return out


def _axis(name: str, spec: Any) -> list[float | int]:
    if isinstance(spec, list):
        if not spec:
            raise SpecError(f"grid.{name}: an empty list")
        return list(spec)
    if isinstance(spec, dict):
        if "linspace" in spec or "logspace" in spec:
            kind = "linspace" if "linspace" in spec else "logspace"
            args = spec[kind]
            if not (isinstance(args, list) and len(args) == 3):
                raise SpecError(f"grid.{name}.{kind}: expected [start, stop, n]")
            lo, hi, n = float(args[0]), float(args[1]), int(args[2])
            if n < 1:
                raise SpecError(f"grid.{name}.{kind}: n = {n} must be at least 1")
            if kind == "logspace":
                if not (lo > 0 and hi > 0):
                    raise SpecError(f"grid.{name}.logspace: start and stop are values (not exponents) and must be > 0")
                return [float(v) for v in np.geomspace(lo, hi, n)]
            return [float(v) for v in np.linspace(lo, hi, n)]
    raise SpecError(f"grid.{name}: expected a list of values or {{linspace|logspace = [start, stop, n]}}")


def _samples(table: Mapping[str, Any]) -> list[dict[str, float | int]]:
    for key in ("n", "seed", "ranges"):
        if key not in table:
            raise SpecError(f"samples.{key} is required (n, seed, method, ranges)")
    n, seed = int(table["n"]), int(table["seed"])
    method = table.get("method", "lhs")
    if method not in ("lhs", "random"):
        raise SpecError(f"samples.method = {method!r}: expected lhs or random")
    ranges = table["ranges"]
    rng = np.random.default_rng(seed)
    names = sorted(ranges)
    cols: dict[str, np.ndarray[Any, Any]] = {}
    for name in names:
        r = ranges[name]
        lo, hi, log = float(r["min"]), float(r["max"]), bool(r.get("log", False))
        if not hi > lo or (log and lo <= 0):
            raise SpecError(f"samples.ranges.{name}: need min < max (and min > 0 with log = true)")
        if method == "lhs":
            u = (rng.permutation(n) + rng.random(n)) / n
        else:
            u = rng.random(n)
        cols[name] = np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo))) if log else lo + u * (hi - lo)
    return [{name: float(cols[name][i]) for name in names} for i in range(n)]


def _case(name: str, table: Mapping[str, Any]) -> Case:
    where = f"case {name!r}"
    unknown = set(table) - CASE_KEYS
    if unknown:
        raise SpecError(f"{where}: unknown key(s) {sorted(unknown)}")
    if "stop_time" not in table:
        raise SpecError(f"{where}: stop_time is required")
    stop = float(table["stop_time"])
    if not (math.isfinite(stop) and stop > 0):
        raise SpecError(f"{where}: stop_time = {stop} must be > 0")
    if ("maneuver" in table) == ("mission" in table):
        raise SpecError(f"{where}: give exactly one of [maneuver] and [mission]")
    maneuver = None
    mission = None
    if "maneuver" in table:
        try:
            maneuver = Maneuver.from_table(table["maneuver"])
        except (TypeError, ValueError) as e:
            raise SpecError(f"{where}: {e}") from None
    else:
        script = table["mission"].get("script") if isinstance(table["mission"], dict) else None
        if not isinstance(script, str) or not script:
            raise SpecError(f"{where}: mission.script must name a Lua file (resources/-relative or absolute)")
        mission = script
    metrics = table.get("metrics", {})
    for mname, m in metrics.items():
        if not isinstance(m, dict) or m.get("kind") not in KINDS:
            raise SpecError(f"{where}: metrics.{mname}: kind must be one of {', '.join(KINDS)}")
    timeout = float(table.get("timeout", 600.0))
    return Case(
        name=name,
        stop_time=stop,
        maneuver=maneuver,
        mission=mission,
        parameters=dict(table.get("parameters", {})),
        outputs=tuple(table.get("outputs", [])),
        metrics=metrics,
        timeout=timeout,
    )


def parse(data: Mapping[str, Any], source: pathlib.Path | None = None) -> Sweep:
    """A sweep from a parsed TOML document."""
    unknown = set(data) - TOP_KEYS
    if unknown:
        raise SpecError(f"unknown top-level key(s) {sorted(unknown)}; known: {sorted(TOP_KEYS)}")
    if ("grid" in data) == ("samples" in data):
        raise SpecError("give exactly one of [grid] and [samples]")
    if "grid" in data:
        names = list(data["grid"])
        axes = [_axis(n, data["grid"][n]) for n in names]
        samples = [dict(zip(names, combo)) for combo in itertools.product(*axes)]
    else:
        samples = _samples(data["samples"])
    defaults = {k: v for k, v in data.items() if k in CASE_KEYS}
    cases_raw = data.get("case", [{"name": "main"}])
    cases = []
    for raw in cases_raw:
        merged = copy.deepcopy(defaults)
        for k, v in raw.items():
            if k in ("parameters", "metrics") and isinstance(v, dict):
                merged[k] = {**merged.get(k, {}), **v}
            else:
                merged[k] = v
        if "maneuver" in raw:
            merged.pop("mission", None)
        if "mission" in raw:
            merged.pop("maneuver", None)
        name = merged.pop("name", None)
        if not isinstance(name, str):
            raise SpecError("every [[case]] needs a name")
        cases.append(_case(name, merged))
    if len({c.name for c in cases}) != len(cases):
        raise SpecError("case names must be unique")
    sweep_name = str(data.get("sweep", {}).get("name", source.stem if source else "sweep"))
    sweep = Sweep(name=sweep_name, cases=tuple(cases), samples=tuple(samples), source=source)
    seen: dict[str, Point] = {}
    for p in sweep.points():
        if p.key in seen:
            raise SpecError(f"case {p.case.name!r}: the points {dict(seen[p.key].values)} and "
                            f"{dict(p.values)} are the same run (a value repeated in the grid?)")
        seen[p.key] = p
    return sweep


def load(path: str | pathlib.Path) -> Sweep:
    """Reads and checks a sweep file; errors name the file and the key."""
    p = pathlib.Path(path)
    try:
        data = tomllib.loads(p.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{p}: {e}") from None
    try:
        return parse(data, p)
    except SpecError as e:
        raise SpecError(f"{p}: {e}") from None
