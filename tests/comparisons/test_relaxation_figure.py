"""Book 7.6 (Fig. 7.2), the quick form of `spamcv reproduce fig7.2`: the relaxed embedded-atom column of width
L = 10 has the force-balance profile rho(y) = [2 + sqrt(1 + 6 g (H - y))]/3."""

import csv

from comparisons import figures


def test_book_7_6_the_column_settles_onto_the_force_balance_profile(tmp_path):
    """Measured: the contour heights of rho = 1.1 ... 1.9 within 0.028 L of the analytic ones (0.3 of a spacing),
    interior rms of rho - rho(y) 0.0022."""
    entries = {e["name"]: e for e in figures.make("fig7.2", tmp_path, quick=True)}
    assert entries["interior rms of rho - rho(y), L = 10"]["ours"] < 0.005
    with (tmp_path / "fig7.2.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 5
    for r in rows:
        assert abs(float(r["difference_over_L"])) < 0.05, r
    assert (tmp_path / "fig7.2.png").stat().st_size > 10_000
