"""The shared JSON writer: strict JSON (null for NaN and infinities), numpy values as numbers, atomic."""

import json
import math

import numpy as np

from spam.core.jsonio import nan_for_null, write_json
from spam.core.result import Result


def test_nan_is_written_as_null(tmp_path):
    path = write_json(tmp_path / "a.json", {"x": float("nan"), "y": [np.float64(np.inf), np.int64(3)],
                                            "z": np.array([1.0, np.nan]), "ok": np.bool_(True)})
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text) == {"x": None, "y": [None, 3], "z": [1.0, None], "ok": True}
    assert [p.name for p in tmp_path.iterdir()] == ["a.json"]  # no temporary left behind


def test_rows_read_back_have_nan_again():
    (row,) = nan_for_null([{"error": None, "N": 5}])
    assert math.isnan(row["error"]) and row["N"] == 5


def test_result_json_is_strict(tmp_path):
    r = Result("spam", out_dir=tmp_path)
    r.record({"time": 0.0, "kinetic_energy": float("nan")})
    r.final = {"error": float("inf")}
    r.write()
    data = json.loads((tmp_path / "result.json").read_text(), parse_constant=lambda c: 1 / 0)
    assert data["series"]["kinetic_energy"] == [None] and data["final"]["error"] is None
    assert set(data["provenance"]["libraries"]) == {"numpy", "numba", "scipy"}
