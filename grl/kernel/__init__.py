"""GRL in Jupyter: the `grl` kernel and the `%%grl` cell magic, on the public API.

Nothing here is imported by `import grl`; ipykernel and IPython are imported only by
the kernel's process and by `%load_ext grl`.
"""


def load_ipython_extension(ipython) -> None:
    """`%load_ext grl` (or `%load_ext grl.kernel`): register the `%%grl` cell magic."""
    from grl.kernel.magic import load_ipython_extension as load

    load(ipython)


__all__ = ["load_ipython_extension"]
