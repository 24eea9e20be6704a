"""Which files are test files: imported by the pytest plugin before anything else of grl
(it must stay cheap: no imports)."""

PATTERNS = ("*.test.grl", "test_*.grl")


def is_test_file(name: str) -> bool:
    """Whether a file name is a test file's: `*.test.grl` or `test_*.grl`."""
    return name.endswith(".test.grl") or (name.startswith("test_") and name.endswith(".grl"))
