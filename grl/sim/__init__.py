"""sim: filled by a later issue (see issues)."""
