"""Shared matplotlib set-up: a non-interactive backend, one style, PNG bytes out."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "figure.dpi": 110, "savefig.dpi": 110, "font.size": 9, "axes.grid": True,
    "grid.alpha": 0.3, "axes.spines.top": False, "axes.spines.right": False,
    "legend.frameon": False, "svg.hashsalt": "sailopt",
}


def new_figure(width_in: float = 7.0, height_in: float = 4.0, **kwargs):
    with plt.rc_context(STYLE):
        return plt.subplots(figsize=(width_in, height_in), **kwargs)


def png_bytes(fig) -> bytes:
    """Render and close; metadata stripped so the same figure gives the same bytes."""
    buf = io.BytesIO()
    with plt.rc_context(STYLE):
        fig.tight_layout()
        fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
