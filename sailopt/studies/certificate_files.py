"""The certificate's checks of a result folder's shape and provenance (``sailopt check``,
:mod:`.certificate`): the folder holds exactly the files the result writes (:func:`file_set_checks`,
:func:`report_files`), ``log/`` exactly the search log's files and is named as not certified
(:func:`log_checks`), and result.json's ``run`` and ``versions`` are well-formed
(:func:`provenance_checks`)."""

from __future__ import annotations

import math
import re
from pathlib import Path

from .recompute import Check
from .results import LOG_FOLDER


def failed(name: str) -> Check:
    """A failing check with no value: one line naming what is wrong."""
    return Check(name, 0.0, None, "-", False)


FOLDERS = ("points", LOG_FOLDER)
"""Entries of a result folder that are folders, each checked on its own (``points/`` by
:mod:`.stored_points`, ``log/`` by :func:`log_checks`)."""


def file_set_checks(d: Path, expected: set[str]) -> list[Check]:
    """The folder's entries must be exactly ``expected``: a missing or an extra one fails,
    named; each is a regular file, except the folders of :data:`FOLDERS`."""
    present = {p.name for p in d.iterdir()}
    out = [failed(f"file {name}: missing") for name in sorted(expected - present)]
    out += [failed(f"file {name}: not a file this result writes")
            for name in sorted(present - expected - {"points"})]
    out += [failed(f"file {name}: not a regular file") for name in sorted(present & expected)
            if name not in FOLDERS and ((d / name).is_symlink() or not (d / name).is_file())]
    out.append(Check(f"files of the result ({len(expected)} expected)", float(len(out)), 0.0,
                     "differences", not out))
    return out


def log_checks(d: Path, log: dict) -> list[Check]:
    """``log/``: the search log (IPOPT's iteration history, every stage's wall time). No check
    can recompute it (it depends on the machine and on re-running the whole search), so it is
    outside the certified set: the certificate reads none of its numbers, result.json, the
    other CSVs and the report are computed without it, and it is named as not certified. Its
    shape is the writer's: a real folder with exactly the files the rebuilt bundle writes,
    each a regular file (nothing else may hide there)."""
    folder = d / LOG_FOLDER
    want = {f"{name}.csv" for name in log}
    if not want:
        return []
    if folder.is_symlink() or not folder.is_dir():
        return [failed(f"{LOG_FOLDER}/: missing or not a folder")]
    present = {p.name for p in folder.iterdir()}
    bad = [f"{LOG_FOLDER}/{n}: missing" for n in sorted(want - present)]
    bad += [f"{LOG_FOLDER}/{n}: not a file this result writes" for n in sorted(present - want)]
    bad += [f"{LOG_FOLDER}/{n}: not a regular file" for n in sorted(want & present)
            if (folder / n).is_symlink() or not (folder / n).is_file()]
    checks = [failed(b) for b in bad]
    checks.append(Check(f"{LOG_FOLDER}/: the search log's files ({len(want)} expected)",
                        float(len(bad)), 0.0, "differences", not bad))
    checks.append(Check(f"NOT CERTIFIED: {LOG_FOLDER}/ ({', '.join(sorted(want))}: the search "
                        "log, not recomputable; no figure of the result is computed from it)",
                        0.0, None, "-", True, "README: The certificate"))
    return checks


RUN_NOTES = {"pareto": ("pareto_points_reused",),
             "control": ("sweep_points_computed", "sweep_points_reused")}
"""The counts a kind's run adds to result.json's ``run`` block (:attr:`.outcome.StudyOutcome.
run_notes`)."""
_VERSION = re.compile(r"\d+(\.\d+)*([.+\-]?[0-9A-Za-z.+\-]*)?")
_TEXT = re.compile(r"[0-9A-Za-z_.\-]{0,40}")


def provenance_checks(result: dict, n_points: int | None = None) -> list[Check]:
    """result.json's ``run`` (when the run finished, how long it took, on what machine, what it
    reused) and ``versions`` (the software that wrote the result) are provenance, not figures of
    the result: no check can recompute them (a re-run is another run), so they are not
    certified, and the certificate says so in one line. What can be checked is that they are
    well-formed: exactly the keys the writer writes (:func:`.results.run_info`, the kind's
    :data:`RUN_NOTES`, :func:`.results.versions`), a finished time in ISO 8601, a finite
    non-negative wall time, version strings that read as versions, short plain machine names,
    counts that are integers (a Pareto run reuses at most its ``n_points`` points); anything else
    fails, named."""
    import datetime

    from .results import versions

    kind = result.get("kind")
    bad: list[str] = []
    run = result.get("run")
    if not isinstance(run, dict):
        bad.append("run: missing or not a mapping")
    else:
        notes = RUN_NOTES.get(kind, ())
        want = {"finished_utc", "wall_time_s", "machine", "system", *notes}
        bad += [f"run.{k}: missing" for k in sorted(want - set(run))]
        bad += [f"run.{k}: not a field sailopt writes" for k in sorted(set(run) - want)]
        try:
            datetime.datetime.fromisoformat(run.get("finished_utc"))
        except (TypeError, ValueError):
            if "finished_utc" in run:
                bad.append("run.finished_utc: not an ISO 8601 time")
        wall = run.get("wall_time_s")
        if "wall_time_s" in run and (isinstance(wall, bool) or not isinstance(wall, int | float)
                                     or not math.isfinite(wall) or wall < 0):
            bad.append("run.wall_time_s: not a finite non-negative number")
        for k in ("machine", "system"):
            if k in run and not (isinstance(run[k], str) and _TEXT.fullmatch(run[k])):
                bad.append(f"run.{k}: not a short plain name")
        for k in notes:
            v = run.get(k)
            if k in run and (isinstance(v, bool) or not isinstance(v, int) or v < 0
                             or (n_points is not None and v > n_points)):
                bad.append(f"run.{k}: not a count of this result's points")
    ver = result.get("versions")
    if not isinstance(ver, dict):
        bad.append("versions: missing or not a mapping")
    else:
        want = set(versions())
        bad += [f"versions.{k}: missing" for k in sorted(want - set(ver))]
        bad += [f"versions.{k}: not a field sailopt writes" for k in sorted(set(ver) - want)]
        for k in sorted(want & set(ver)):
            v = ver[k]
            ok = isinstance(v, str) and (_VERSION.fullmatch(v) if k in (
                "sailopt", "casadi", "numpy", "python") else _TEXT.fullmatch(v))
            if not ok:
                bad.append(f"versions.{k}: {str(v)[:20]!r} does not read as a version")
    checks = [failed(f"provenance: {b}") for b in bad[:12]]
    checks.append(Check("run and versions well-formed (provenance)", float(len(bad)), 0.0,
                        "differences", not bad))
    checks.append(Check("NOT CERTIFIED: run, versions (provenance: when, how long, on what "
                        "machine and by which software the result was written; checked "
                        "well-formed only)", 0.0, None, "-", True, "README: The certificate"))
    return checks


def report_files(d: Path) -> set[str]:
    """report.md, report.html and the figures report.md shows (figures and reports are
    presentations of the certified figures, regenerated by ``sailopt report``; their bytes are
    not compared)."""
    try:
        text = (d / "report.md").read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        text = ""
    return {"report.md", "report.html", *re.findall(r"\bfig_[A-Za-z0-9_]+\.png", text)}
