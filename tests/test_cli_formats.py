"""Formats a viewer reads: each VTU carries its time (TimeValue) and, for a thermal scene, the temperature;
fields.pvd lists a run's snapshots as one time series; the series is also series.csv."""

import csv
import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np

from comparisons.cli import main


def test_a_thermal_run_writes_timed_vtu_a_collection_and_csv(tmp_path):
    out = tmp_path / "heat"
    assert main(["run", "verify-heat-mode", "--set", "time.t_end=1.0", "--set", "output.every=2", "--set",
                 "output.snapshots=2", "--out", str(out), "--quiet"]) == 0
    r = json.loads((out / "result.json").read_text())
    sets = ET.parse(out / "fields.pvd").getroot().find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in sets] == [s["time"] for s in r["snapshots"]] == [0.0, 0.5, 1.0]
    for d in sets:
        path = out / d.get("file")
        mesh = meshio.read(path)
        assert "temperature" in mesh.point_data
        stamp = ET.parse(path).getroot().find("UnstructuredGrid/FieldData/DataArray")
        assert stamp.get("Name") == "TimeValue" and float(stamp.text) == float(d.get("timestep"))
    rows = list(csv.DictReader((out / "series.csv").open()))
    assert [float(row["time"]) for row in rows] == r["series"]["time"]
    assert np.allclose([float(row["total_energy"]) for row in rows], r["series"]["total_energy"], rtol=0, atol=0)
