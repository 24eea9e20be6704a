"""runtime: filled by a later issue (see issues)."""
