"""Tables and small documents on disk: atomic writes, parquet or CSV chosen by suffix, JSON metadata.

Parquet files are written without pandas' index and with the metadata given (stored as JSON in the
schema), so that the same frame gives the same bytes.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import pandas as pd

METADATA_KEY = b"elastocap"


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


def write_table(frame: pd.DataFrame, path, metadata: dict | None = None) -> None:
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
        _atomic(path, lambda tmp: frame.to_csv(tmp, index=False, float_format="%.12g", lineterminator="\n"))


def read_table(path) -> pd.DataFrame:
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
