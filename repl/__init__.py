"""The interactive GRL REPL: the prompt_toolkit application (app.py) in front of
grl.interactive's session, which the Jupyter kernel shares."""
