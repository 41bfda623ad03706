"""Results: fields at output times, time series, final diagnostics and provenance, written to disk as they come."""

from spam.core.result.provenance import code_version, provenance
from spam.core.result.result import Result, SimulationError, read_result
from spam.core.result.driver import run_steps

__all__ = ["Result", "SimulationError", "read_result", "run_steps", "code_version", "provenance"]
