"""Code generation targets beside the Python step function: C (`grl.backends.c`)."""
