"""Hypothesis runs derandomized in the normal suite, so CI is reproducible; the `fuzz` marker's
long runs use the 'fuzz' profile (random) — select it with HYPOTHESIS_PROFILE=fuzz."""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None)
settings.register_profile("fuzz", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
