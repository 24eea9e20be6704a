"""The interactive GRL REPL (prompt_toolkit); uses only grl's public API."""
