"""Parameter studies of BioFish.fmu on Dask: sweep files, named maneuvers, metrics,
a runner that streams results to Parquet and resumes. See python/README.md."""

from .maneuvers import Maneuver
from .runner import Report, Store, run_in_process, run_sweep
from .spec import Case, Point, SpecError, Sweep, load, parse

__all__ = ["Case", "Maneuver", "Point", "Report", "SpecError", "Store", "Sweep", "load", "parse",
           "run_in_process", "run_sweep"]
