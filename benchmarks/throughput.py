"""`spamcv bench`: every solver's throughput benchmark, one table each (README numbers come from here).

Each module listed in SUITES provides `run(args) -> list[dict]` rows (with a `benchmark` column naming the case).
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

#: suite name -> module in benchmarks/
SUITES = {
    "spam": "spam_throughput",
    "fd": "fd_throughput",
    "fe": "fe_throughput",
    "solids": "solids_throughput",
}


def main(args) -> int:
    from comparisons.report import markdown_table
    from spam.core.jsonio import write_json
    from spam.core.result import provenance

    chosen = args.only or list(SUITES)
    report = {"provenance": provenance(), "suites": {}}
    for name in chosen:
        try:
            module = importlib.import_module(SUITES[name])
        except ModuleNotFoundError as exc:
            print(f"[{name}] benchmark not available: {exc}")
            continue
        rows = module.run(args)
        report["suites"][name] = rows
        print(f"\n## {name}\n")
        print(markdown_table(rows))
        sys.stdout.flush()
    if args.json:
        write_json(args.json, report)
        print(f"\nwrote {args.json}")
    return 0
