"""A bench's rows on disk: results.csv and results.json, each written whole or not at all.

A bench writes the rows measured so far after each one (a temporary file renamed over the old):
an interrupted or crashed run keeps every row it finished, and a reader never sees half a file.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from pathlib import Path

from domain.store.atomic_file import write_atomic


def write_rows(
    data: Sequence[dict[str, object]], out: Path, csv_data: Sequence[dict[str, object]] = ()
) -> list[Path]:
    """``data`` as ``out``/results.json and (``csv_data`` if given, else ``data``) as
    ``out``/results.csv; the two paths."""
    out.mkdir(parents=True, exist_ok=True)
    rows = csv_data or data
    fh = io.StringIO(newline="")
    w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["robots"])
    w.writeheader()
    w.writerows(rows)
    write_atomic(out / "results.csv", fh.getvalue().encode())
    write_atomic(out / "results.json", json.dumps(list(data), indent=1, default=str).encode())
    return [out / "results.csv", out / "results.json"]
