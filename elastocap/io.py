"""Tables and small documents on disk: atomic writes, parquet or CSV chosen by suffix, JSON metadata.

Parquet files are written without pandas' index and with the metadata given (stored as JSON in the
schema), so that the same frame gives the same bytes.
"""

from __future__ import annotations

import csv
import json
import math
import numbers
import os
import tempfile
from pathlib import Path

import numpy as np

METADATA_KEY = b"elastocap"
CSV_FLOAT_FORMAT = "%.12g"


def _atomic(path, write):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_table(frame, path, metadata: dict | None = None) -> None:
    """Write `frame` to `path` (parquet for .parquet, else CSV), atomically."""
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pandas(frame, preserve_index=False)
        if metadata:
            meta = dict(table.schema.metadata or {})
            meta[METADATA_KEY] = json.dumps(metadata, sort_keys=True, default=float).encode()
            table = table.replace_schema_metadata(meta)
        _atomic(path, lambda tmp: pq.write_table(table, tmp, compression="zstd"))
    else:
        _atomic(path, lambda tmp: frame.to_csv(tmp, index=False, float_format=CSV_FLOAT_FORMAT, lineterminator="\n"))


def _csv_field(value):
    """A value as ``write_table`` writes it to CSV: floats by ``CSV_FLOAT_FORMAT``, NaN and None empty."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_, str)):
        return str(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return "" if math.isnan(value) else CSV_FLOAT_FORMAT % value
    return str(value)


def write_rows_csv(columns, rows, path) -> None:
    """Rows of plain values under ``columns`` to a CSV at ``path``, atomically, as ``write_table`` writes the same
    table from a DataFrame (without loading pandas)."""
    def write(tmp):
        with open(tmp, "w", newline="") as handle:
            out = csv.writer(handle, lineterminator="\n")
            out.writerow(columns)
            out.writerows([_csv_field(v) for v in row] for row in rows)

    _atomic(path, write)


def read_table(path):
    import pandas as pd

    path = Path(path)
    return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)


def read_metadata(path) -> dict:
    import pyarrow.parquet as pq

    meta = pq.read_schema(path).metadata or {}
    return json.loads(meta[METADATA_KEY]) if METADATA_KEY in meta else {}


def write_json(obj, path) -> None:
    text = json.dumps(obj, indent=2, sort_keys=True, default=float) + "\n"
    _atomic(path, lambda tmp: Path(tmp).write_text(text))


def read_json(path):
    return json.loads(Path(path).read_text())


def write_text(text: str, path) -> None:
    _atomic(path, lambda tmp: Path(tmp).write_text(text))
