"""Helpers the certificate's fault-injection tests share: a result folder copied into a tmp
folder, and result.json edited in place there (never the committed results)."""

import json
import shutil
from pathlib import Path


def copy_result(src: Path, tmp_path: Path) -> Path:
    """A copy of the result folder ``src`` inside ``tmp_path`` (same folder name)."""
    dst = tmp_path / src.name
    shutil.copytree(src, dst)
    return dst


def edit_result_json(folder: Path, fn) -> None:
    """Apply ``fn`` to the parsed result.json of ``folder`` and write it back."""
    path = folder / "result.json"
    r = json.loads(path.read_text())
    fn(r)
    path.write_text(json.dumps(r))
