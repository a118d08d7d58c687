"""Multi-point studies: independent points computed serially, on a local Dask cluster or on an
existing Dask scheduler, each stored atomically as it finishes, so ``--resume`` recomputes only
what is missing and a run killed at any moment loses nothing and repeats nothing.

A point is a pure function of its JSON input (``fn(payload) -> dict``), so serial, resumed and
distributed runs give identical results. Point files live in a hidden folder beside the result
(``.<name>.points/``) while the study runs and are carried into ``<result>/points/`` with it.
Each point file carries the SHA-256 of its payload and result (:func:`sealed_text`); a point
whose hash does not match is recomputed on ``--resume`` and fails ``sailopt check``."""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .results import atomic_write_text, points_folder, points_store, to_json_text


@dataclass(frozen=True)
class Execution:
    """How to run a study's points: result folder (for point files), resume, Dask workers or
    scheduler address, progress output."""

    out_dir: Path | None = None
    resume: bool = False
    workers: int | None = None
    scheduler: str | None = None
    quiet: bool = False


@dataclass
class PointRun:
    """What :func:`run_points` did: results in input order, and how many were computed/reused."""

    results: list[dict]
    computed: int = 0
    reused: int = 0
    keys: list[str] = field(default_factory=list)


def point_key(name: str, payload: dict) -> str:
    digest = hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:16]
    return f"{name}-{digest}"


def _progress(done: int, total: int, quiet: bool) -> None:
    if quiet or total <= 1:
        return
    width = 30
    filled = int(width * done / total)
    sys.stderr.write(f"\r  [{'#' * filled}{'.' * (width - filled)}] {done}/{total} points")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def sha256_of(obj) -> str:
    """SHA-256 of the canonical JSON of ``obj`` (sorted keys, no spaces, finite numbers)."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def sealed_text(record: dict) -> str:
    """A point file's text: ``record`` in its JSON form plus ``sha256``, the hash of that
    form's canonical JSON (:func:`sha256_of`)."""
    data = json.loads(to_json_text(record))
    data.pop("sha256", None)
    return to_json_text(data | {"sha256": sha256_of(data)})


def unsealed(text: str) -> dict | None:
    """The record of a point file's text, or None when it is not JSON, has no hash or its hash
    does not match its contents (an edited point is never trusted)."""
    try:
        data = json.loads(text)
    except ValueError:
        return None
    if not isinstance(data, dict):
        return None
    digest = data.pop("sha256", None)
    try:
        ok = isinstance(digest, str) and digest == sha256_of(data)
    except ValueError:  # a non-finite number
        return None
    return data if ok else None


def read_sealed(path: Path) -> dict | None:
    """:func:`unsealed` of a regular file (a symlink, a folder or an unreadable file: None)."""
    if path.is_symlink() or not path.is_file():
        return None
    try:
        return unsealed(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError):
        return None


def _load(path: Path, payload: dict) -> dict | None:
    stored = read_sealed(path)  # missing, unreadable or tampered: recomputed
    if stored is None or stored.get("payload") != payload or "result" not in stored:
        return None
    return stored["result"]


def _existing(out_dir: Path | None, key: str, payload: dict) -> dict | None:
    if out_dir is None:
        return None
    for folder in (points_folder(out_dir), out_dir / "points"):
        found = _load(folder / f"{key}.json", payload)
        if found is not None:
            return found
    return None


def _client(ex: Execution):
    if ex.scheduler:  # probed, then connected within a deadline; any failure is one input error
        from .dask_client import connect_client

        return connect_client(ex.scheduler), None
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=ex.workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster), cluster


def run_points(name: str, payloads: list[dict], fn: Callable[[dict], dict],
               ex: Execution, accept: Callable[[int, dict], bool] | None = None) -> PointRun:
    """Compute ``fn(payload)`` for every payload (skipping stored ones when resuming), storing each
    result atomically as it finishes; returns the results in input order. ``accept(i, result)``
    (resume only) re-checks a stored result whose hash matches (the hash is a checksum, not a
    signature): one it rejects is computed again."""
    keys = [point_key(name, p) for p in payloads]
    results: list[dict | None] = [None] * len(payloads)
    run = PointRun(results=[], keys=keys)
    store = points_store(ex.out_dir) if ex.out_dir is not None else None
    if ex.resume:
        for i, (k, p) in enumerate(zip(keys, payloads, strict=True)):
            results[i] = _existing(ex.out_dir, k, p)
            if results[i] is not None and accept is not None and not accept(i, results[i]):
                results[i] = None
        run.reused = sum(r is not None for r in results)
    todo = [i for i, r in enumerate(results) if r is None]
    done = len(payloads) - len(todo)
    _progress(done, len(payloads), ex.quiet)

    def keep(i: int, res: dict) -> None:
        nonlocal done
        results[i] = res
        if store is not None:
            atomic_write_text(store / f"{keys[i]}.json",
                              sealed_text({"payload": payloads[i], "result": res}))
        done += 1
        _progress(done, len(payloads), ex.quiet)

    if todo and (ex.workers or ex.scheduler):
        from dask.distributed import as_completed

        client, cluster = _client(ex)
        try:
            futures = {client.submit(fn, payloads[i], pure=False): i for i in todo}
            for fut in as_completed(futures):
                keep(futures[fut], fut.result())
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    else:
        for i in todo:
            keep(i, fn(payloads[i]))
    run.computed = len(todo)
    run.results = [r for r in results if r is not None]
    return run
