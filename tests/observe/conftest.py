"""The observe tests need the observe extra (the test extra includes it)."""

import pytest

pytest.importorskip("foxglove", reason="the observe extra: pip install 'grl[observe]'")
pytest.importorskip("mcap", reason="the observe extra: pip install 'grl[observe]'")
