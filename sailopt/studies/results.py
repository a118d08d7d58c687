"""Result directories: result.json plus CSV tables, written atomically.

Everything is first written into a hidden sibling folder and moved into place with ``os.replace``
only when complete, so an interrupted run leaves either the previous result or none — never a half
file. JSON is written with sorted keys and no NaN (non-finite numbers become null and are listed
under ``non_finite``), so the same study gives the same bytes apart from the ``run`` block.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import platform
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._version import BLAS_THREAD_VARIABLES, __version__
from ..errors import StudyInputError
from .ownership import MARKER_NAME, check_output_folder, hidden_sibling, is_owned, marker_text

_SAFE_NAME = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.")


def versions() -> dict[str, str]:
    import casadi

    return {"sailopt": __version__, "casadi": casadi.__version__, "numpy": np.__version__,
            "python": platform.python_version()} | {
                name.lower(): os.environ.get(name, "") for name in BLAS_THREAD_VARIABLES}


def _clean(obj: Any, where: str, bad: list[str]) -> Any:
    if isinstance(obj, dict):
        return {str(k): _clean(v, f"{where}.{k}" if where else str(k), bad) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v, f"{where}[{i}]", bad) for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist(), where, bad)
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        if not math.isfinite(x):
            bad.append(where)
            return None
        return x
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def to_json_text(obj: dict) -> str:
    """Deterministic JSON (sorted keys, finite numbers only, trailing newline)."""
    bad: list[str] = []
    cleaned = _clean(obj, "", bad)
    if bad:
        cleaned["non_finite"] = sorted(set(cleaned.get("non_finite", [])) | set(bad))
    return json.dumps(cleaned, indent=2, sort_keys=True, allow_nan=False) + "\n"


def csv_text(header: list[str], rows: list[list[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([f"{x:.10g}" if isinstance(x, float) else x for x in r])
    return buf.getvalue()


@dataclass
class ResultBundle:
    """All files of one result directory, assembled in memory before anything touches the disk."""

    result: dict
    tables: dict[str, tuple[list[str], list[list[Any]]]] = field(default_factory=dict)
    files: dict[str, bytes] = field(default_factory=dict)
    log: dict[str, tuple[list[str], list[list[Any]]]] = field(default_factory=dict)
    """Tables of the search log, written under ``log/`` (:data:`LOG_FOLDER`): records of how
    the solver got there (iteration history, wall times) that no check can recompute; the
    certificate names them as not certified, and nothing in result.json, the other tables or
    the report is computed from them."""

    def add_table(self, name: str, header: list[str], rows: list[list[Any]]) -> None:
        self.tables[name] = (header, rows)

    def add_log(self, name: str, header: list[str], rows: list[list[Any]]) -> None:
        self.log[name] = (header, rows)


LOG_FOLDER = "log"
"""Sub-folder of a result with its search log (not certified; see :class:`ResultBundle`)."""


def _check_name(name: str) -> None:
    if not name or set(name) - _SAFE_NAME or name.startswith("."):
        raise ValueError(f"result file name {name!r} is not a plain file name")


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def umask_mode(directory: bool) -> int:
    """The mode a plain ``open``/``mkdir`` would give under the process's umask (tempfile's
    folders and files are 0700/0600, which would hide a result from its readers)."""
    return (0o777 if directory else 0o666) & ~_umask()


def atomic_write_text(path: Path, text: str) -> None:
    """Write one file atomically (temp file in the same folder, fsync, os.replace)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.chmod(tmp, umask_mode(directory=False))
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_bundle(out_dir: str | Path, bundle: ResultBundle) -> Path:
    """Write ``bundle`` as the directory ``out_dir``, replacing a previous sailopt result
    atomically; a folder sailopt did not write is refused (see :mod:`.ownership`)."""
    out = check_output_folder(out_dir)
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.tmp-"))
    os.chmod(staging, umask_mode(directory=True))
    try:
        study_name = str(bundle.result.get("study", {}).get("name", out.name))
        (staging / MARKER_NAME).write_text(marker_text(study_name), encoding="utf-8")
        (staging / "result.json").write_text(to_json_text(bundle.result), encoding="utf-8")
        for name, (header, rows) in bundle.tables.items():
            _check_name(name)
            (staging / f"{name}.csv").write_text(csv_text(header, rows), encoding="utf-8")
        for name, data in bundle.files.items():
            _check_name(name)
            (staging / name).write_bytes(data)
        if bundle.log:
            (staging / LOG_FOLDER).mkdir()
            for name, (header, rows) in bundle.log.items():
                _check_name(name)
                (staging / LOG_FOLDER / f"{name}.csv").write_text(csv_text(header, rows),
                                                                  encoding="utf-8")
        _keep_points(out, staging)
        old = None
        if out.exists():
            old = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.old-"))
            os.replace(out, old / "previous")
        os.replace(staging, out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        running = points_folder(out)
        if is_owned(running):
            shutil.rmtree(running, ignore_errors=True)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return out


def points_folder(out_dir: Path) -> Path:
    """Where a multi-point study stores its finished points while it runs (hidden, beside the
    result folder)."""
    return hidden_sibling(Path(out_dir), "points")


def points_store(out_dir: Path) -> Path:
    """The running study's points folder, created with sailopt's marker; a folder of that name
    that sailopt did not write is refused, never written into."""
    store = points_folder(out_dir)
    if store.exists() and not is_owned(store) and (store.is_symlink() or any(store.iterdir())):
        raise StudyInputError(f"{store.name!r} beside the result folder was not written by "
                              "sailopt; move it away or give another --out", "--out")
    if not store.exists():
        store.mkdir(parents=True)
        (store / MARKER_NAME).write_text(marker_text(Path(out_dir).name), encoding="utf-8")
    return store


def _keep_points(out: Path, staging: Path) -> None:
    """Per-point files of resumable studies: the running study's hidden folder, else the previous
    result's ``points/``, become ``points/`` of the new result. Only regular point files are
    copied, never through a symlink."""
    for source in (points_folder(out), out / "points"):
        if source.is_symlink() or not source.is_dir():
            continue
        if source.parent == out.parent and not is_owned(source):
            continue
        target = staging / "points"
        target.mkdir()
        for f in sorted(source.iterdir()):
            if f.suffix == ".json" and f.is_file() and not f.is_symlink():
                shutil.copyfile(f, target / f.name, follow_symlinks=False)
        return


def run_info(wall_time_s: float) -> dict:
    """The part of result.json that may differ between identical runs (time stamp, timing, machine).
    No paths: results are committed and must not name a folder of the machine that made them."""
    import datetime

    return {
        "finished_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "wall_time_s": round(wall_time_s, 3),
        "machine": platform.machine(),
        "system": platform.system(),
    }


def quantity(value: Any, unit: str, description: str = "") -> dict:
    """Design value with its unit, as stored in result.json."""
    out = {"value": value, "unit": unit}
    if description:
        out["description"] = description
    return out


def constraint(name: str, value: float, lower: float | None, upper: float | None, unit: str,
               tol: float = 1e-9, abs_tol: float = 0.0) -> dict:
    """A constraint record; ``satisfied`` allows a relative slack ``tol`` (of max(1, |value|))
    plus an absolute slack ``abs_tol`` in the constraint's unit (a solver's tolerance on a row
    whose bounds are zero)."""
    slack = tol * max(1.0, abs(value)) + abs_tol
    ok = (lower is None or value >= lower - slack) and (upper is None or value <= upper + slack)
    margin = min([x for x in (
        None if lower is None else value - lower,
        None if upper is None else upper - value) if x is not None], default=None)
    return {"name": name, "value": value, "lower": lower, "upper": upper, "unit": unit,
            "satisfied": bool(ok), "margin": margin}


TEXT_COLUMNS = {"case", "model", "status", "return_status", "label", "warm", "claim", "source",
                "paper", "unit", "verdict", "sailopt_as_printed", "consistent_model"}


def _cell(column: str, value: str):
    if column in TEXT_COLUMNS:
        return value
    try:
        return float(value)
    except ValueError:
        return value


def load_tables(result_dir: Path) -> dict:
    tables = {}
    for path in sorted(result_dir.glob("*.csv")):
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        if rows:
            header = rows[0]
            body = [[_cell(h, v) for h, v in zip(header, r, strict=True)] for r in rows[1:]]
            tables[path.stem] = (header, body)
    return tables
