"""A solver's result: provenance, time series (in result.json and series.csv), snapshots (VTU through meshio, each
stamped with its time and listed in fields.pvd, plus raw npz), final diagnostics."""

from __future__ import annotations

import csv
import io
import itertools
import json
import os
import platform
import re
from pathlib import Path

import numpy as np

from spam.core.jsonio import dumps, plain, write_json
from spam.core.result.provenance import provenance


#: the file of a run's full checkpoint, in its output folder
CHECKPOINT = "checkpoint.npz"


class SimulationError(RuntimeError):
    """A run stopped because its state stopped being physical (NaN, negative density, tangled element); `final`
    holds what the run's result says about it (error, step, time), when a run raised it."""

    def __init__(self, message: str, final: dict | None = None):
        super().__init__(message)
        self.final = final or {}


def _write_text(path: Path, text: str):
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)


def _stamp_time(path: Path, time: float):
    """Put the snapshot's time into its VTU as the field TimeValue, which ParaView reads (meshio writes none)."""
    text = path.read_text(encoding="utf-8")
    stamp = (f'<FieldData>\n<DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">'
             f"{time!r}</DataArray>\n</FieldData>\n")
    _write_text(path, text.replace("<UnstructuredGrid>\n", "<UnstructuredGrid>\n" + stamp, 1))


def alive(pid: int) -> bool:
    """Whether process `pid` of this host still runs."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process
        return True
    return True


def read_result(folder) -> dict:
    """The result.json of a run folder. A run whose file still says 'running' while its process (on this host) is
    gone was killed without a chance to write (SIGKILL, power, out of memory): its status reads 'killed'."""
    data = json.loads((Path(folder) / "result.json").read_text())
    prov = data.get("provenance", {})
    if data.get("status") == "running" and prov.get("host") == platform.node() and prov.get("pid") \
            and not alive(int(prov["pid"])):
        data["status"] = "killed"
    return data


def _series(stored: dict) -> dict:
    """Time series read back from JSON, the nulls of non-finite numbers as NaN again."""
    return {k: [float("nan") if v is None else v for v in values] for k, values in stored.items()}


def stopped_message(solver: str, final: dict) -> str:
    """What a run of `solver` that blew up says, from its final values: what went wrong, where and when."""
    return (f"{solver}: {final['error']} at step {final['step']}, t = {final['time']:.6g}; "
            f"last good state kept on disk (tag 'last_good')")


def scene_name(run: dict) -> str:
    """The scene name of a run read by `read_result`: its provenance keeps the scene as loaded (the raw tables
    under provenance.scene.scene), whose [scene] table names it."""
    return run["provenance"]["scene"]["scene"]["scene"]["name"]


class Result:
    """Everything a run produced. With `out_dir` set, each snapshot's files are written as it arrives and the JSON
    whenever the time loop flushes (at least every minute, at every checkpoint and at the end)."""

    def __init__(self, solver: str, scene=None, out_dir=None, resolution: dict | None = None):
        self.solver = solver
        self.scene = scene
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.provenance = provenance(scene, solver=solver)
        self.resolution = dict(resolution or {})
        self.series: dict[str, list] = {}
        self.snapshots: list[dict] = []  # {"time", "step", "vtu", "npz"}
        self.final: dict = {}
        self.status = "running"
        self.wall_seconds = 0.0
        self.counters: dict = {}
        self.sampler = None  # points -> {field name: values} of the final state, attached by the solver
        if self.out_dir is not None:
            (self.out_dir / "fields").mkdir(parents=True, exist_ok=True)

    @classmethod
    def read(cls, folder, scene=None) -> Result:
        """The run written to `folder`, read back as result.json keeps it (status, provenance, resolution, series,
        snapshots with their arrays on disk, final values, counters, wall time)."""
        data = read_result(folder)
        result = cls(data["solver"], scene, folder, data["resolution"])
        result.provenance, result.status, result.snapshots = data["provenance"], data["status"], data["snapshots"]
        result.series = _series(data["series"])
        result.final = {k: float("nan") if v is None else v for k, v in data["final"].items()}
        result.wall_seconds, result.counters = data["wall_seconds"], data["counters"]
        return result

    # -- time series --------------------------------------------------------------------------
    def record(self, values: dict):
        for k, v in values.items():
            self.series.setdefault(k, []).append(float(v))

    def array(self, name: str) -> np.ndarray:
        return np.asarray(self.series[name])

    def curve(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The series `name` against time, as (time, values) arrays."""
        if name == "time" or name not in self.series:
            there = ", ".join(sorted(k for k in self.series if k != "time")) or "none"
            raise KeyError(f"no series {name!r} in this {self.solver} result; its series are: {there}")
        return np.asarray(self.series["time"]), np.asarray(self.series[name])

    # -- fields -------------------------------------------------------------------------------
    def on_grid(self, points) -> dict:
        """The final fields at `points` (n x dim, the scene's coordinates) as {name: values}, sampled the
        solver's own way: SPAM by its kernel average over particles and images, the grid by its interpolation."""
        if self.sampler is None:
            raise ValueError(f"this {self.solver} result carries no field sampler")
        return self.sampler(np.asarray(points, dtype=float))

    # -- snapshots ----------------------------------------------------------------------------
    def snapshot(self, step: int, time: float, mesh=None, arrays: dict | None = None, tag: str | None = None):
        """Keep a field snapshot: `mesh` is a meshio.Mesh (written as VTU), `arrays` the raw state (npz)."""
        entry = {"step": int(step), "time": float(time)}
        tag = tag or f"{len(self.snapshots):05d}"
        if self.out_dir is not None:
            if mesh is not None:
                import meshio

                path = self.out_dir / "fields" / f"fields_{tag}.vtu"
                meshio.write(path, mesh)
                _stamp_time(path, time)
                entry["vtu"] = str(path.relative_to(self.out_dir))
            if arrays is not None:
                path = self.out_dir / "fields" / f"state_{tag}.npz"
                np.savez_compressed(path, time=time, step=step, **arrays)
                entry["npz"] = str(path.relative_to(self.out_dir))
        else:
            entry["arrays"] = arrays
        self.snapshots.append(entry)  # in result.json from the time loop's next flush (not rewritten per snapshot)
        if "vtu" in entry:
            self._write_collection()
        return entry

    def _write_collection(self):
        """fields.pvd: the numbered VTU snapshots with their times, one ParaView time series per run."""
        sets = "".join(f'  <DataSet timestep="{s["time"]!r}" part="0" file="{s["vtu"]}"/>\n' for s in self.snapshots
                       if "vtu" in s and re.fullmatch(r"fields/fields_\d+\.vtu", s["vtu"]))
        _write_text(self.out_dir / "fields.pvd", '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                    f"<Collection>\n{sets}</Collection>\n</VTKFile>\n")

    def snapshot_arrays(self, index: int = -1) -> dict:
        """The raw arrays of a snapshot, from memory or from its npz file."""
        entry = self.snapshots[index]
        if "arrays" in entry:
            return entry["arrays"]
        return dict(np.load(self.out_dir / entry["npz"]))

    # -- checkpoints --------------------------------------------------------------------------
    def write_checkpoint(self, step: int, arrays: dict):
        """checkpoint.npz: the solver's full state `arrays` at `step` with this result (series, snapshots, wall
        time) as it stands, written atomically (a temporary file, then a rename), and result.json with it."""
        if self.out_dir is None:
            return
        tmp = self.out_dir / ".checkpoint.tmp.npz"
        np.savez(tmp, step=step, result=dumps(self.to_dict(), indent=None), **arrays)
        tmp.replace(self.out_dir / CHECKPOINT)
        self.write()

    def discard_checkpoint(self):
        """A finished run needs no checkpoint."""
        if self.out_dir is not None:
            (self.out_dir / CHECKPOINT).unlink(missing_ok=True)

    def restore(self, folder) -> tuple[int, dict]:
        """Take series, snapshots, counters and wall time from the checkpoint in `folder`; returns its step and
        the solver's arrays. The provenance says which run was resumed."""
        with np.load(Path(folder) / CHECKPOINT, allow_pickle=False) as data:
            saved = json.loads(str(data["result"]))
            arrays = {k: data[k] for k in data.files if k not in ("step", "result")}
            step = int(data["step"])
        self.series = _series(saved["series"])
        self.snapshots = saved["snapshots"]
        self.wall_seconds = saved["wall_seconds"]
        self.provenance["resumed"] = {"step": step, "from": saved["provenance"]}
        return step, arrays

    # -- output -------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        snaps = [{k: v for k, v in s.items() if k != "arrays"} for s in self.snapshots]
        return plain({
            "solver": self.solver,
            "status": self.status,
            "provenance": self.provenance,
            "resolution": self.resolution,
            "wall_seconds": self.wall_seconds,
            "counters": self.counters,
            "final": self.final,
            "series": self.series,
            "snapshots": snaps,
        })

    def write(self):
        if self.out_dir is None:
            return
        write_json(self.out_dir / "result.json", self.to_dict())
        self._write_series_csv()

    def _write_series_csv(self):
        """series.csv: the time series, one column per quantity, one row per observation."""
        out = io.StringIO()
        writer = csv.writer(out)
        writer.writerow(self.series)
        writer.writerows(itertools.zip_longest(*self.series.values(), fillvalue=""))
        _write_text(self.out_dir / "series.csv", out.getvalue())
