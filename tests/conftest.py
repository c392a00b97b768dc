"""Test-suite settings: hypothesis draws its examples deterministically (the same examples on every run
and machine), so a CI result is reproducible; set HYPOTHESIS_PROFILE=explore to search with fresh seeds."""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("explore", deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
