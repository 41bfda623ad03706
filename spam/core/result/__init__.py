"""Results: fields at output times, time series, final diagnostics and provenance, written to disk as they come."""

from spam.core.result.provenance import code_version, provenance
from spam.core.result.result import Result, SimulationError, read_result, scene_name
from spam.core.result.driver import Schedule, Stepper, deferred_interrupts, run_steps

__all__ = ["Result", "SimulationError", "read_result", "scene_name", "run_steps", "deferred_interrupts", "Schedule", "Stepper", "code_version", "provenance"]
