"""R7RS files (6.13.1, 6.14): file ports, `call-with-input-file` and the other procedures
that open a file for the extent of a call, `file-exists?` and `delete-file`.

A file is opened with UTF-8 for text; an input file is read whole when it is opened, an
output file is written through the port, which closes it.
"""

from __future__ import annotations

import os

from grl.reader.datum import UNSPECIFIED, MString
from grl.scheme.conditions import error_object
from grl.scheme.lib.args import string_arg
from grl.scheme.lib.ports import (
    BinaryInputPort,
    BinaryOutputPort,
    Port,
    TextInputPort,
    TextOutputPort,
    call_with_port,
    current_input_port,
    current_output_port,
)
from grl.scheme.primitives import Parameter, primitive


def _file_error(proc: str, filename: str, e: OSError) -> Exception:
    reason = e.strerror or str(e)
    return error_object(
        f'{proc}: cannot open "{filename}": {reason}', (MString(filename),), category="file"
    )


def _filename(proc: str, x: object) -> str:
    return string_arg(proc, x).s


def open_file(proc: str, x: object, *, output: bool, binary: bool) -> Port:
    """Open the file named by the Scheme string `x` as a port."""
    name = _filename(proc, x)
    try:
        if output:
            if binary:
                return BinaryOutputPort(name, owned=open(name, "wb"))
            f = open(name, "w", encoding="utf-8")  # the port owns it
            return TextOutputPort(name, target=lambda: f, owned=f)
        if binary:
            with open(name, "rb") as fb:
                return BinaryInputPort(fb.read(), name)
        with open(name, encoding="utf-8") as ft:
            return TextInputPort(ft.read(), name, source=name)
    except OSError as e:
        raise _file_error(proc, name, e) from None
    except UnicodeDecodeError:
        raise error_object(f'{proc}: "{name}" is not UTF-8 text', (), category="file") from None


@primitive("open-input-file", 1)
def open_input_file(x: object) -> Port:
    return open_file("open-input-file", x, output=False, binary=False)


@primitive("open-binary-input-file", 1)
def open_binary_input_file(x: object) -> Port:
    return open_file("open-binary-input-file", x, output=False, binary=True)


@primitive("open-output-file", 1)
def open_output_file(x: object) -> Port:
    return open_file("open-output-file", x, output=True, binary=False)


@primitive("open-binary-output-file", 1)
def open_binary_output_file(x: object) -> Port:
    return open_file("open-binary-output-file", x, output=True, binary=True)


@primitive("file-exists?", 1)
def file_exists(x: object) -> bool:
    return os.path.exists(_filename("file-exists?", x))


@primitive("delete-file", 1)
def delete_file(x: object) -> object:
    name = _filename("delete-file", x)
    try:
        os.remove(name)
    except OSError as e:
        raise error_object(
            f'delete-file: cannot delete "{name}": {e.strerror or e}',
            (MString(name),),
            category="file",
        ) from None
    return UNSPECIFIED


@primitive("call-with-input-file", 2)
def call_with_input_file(filename: object, proc: object) -> object:
    return call_with_port(
        open_file("call-with-input-file", filename, output=False, binary=False), proc
    )


@primitive("call-with-output-file", 2)
def call_with_output_file(filename: object, proc: object) -> object:
    return call_with_port(
        open_file("call-with-output-file", filename, output=True, binary=False), proc
    )


def _with_port(param: Parameter, port: Port, thunk: object) -> object:
    from grl.scheme.calls import call

    saved = param.value
    param.value = port
    try:
        return call(thunk)
    finally:
        param.value = saved
        port.close()


@primitive("with-input-from-file", 2)
def with_input_from_file(filename: object, thunk: object) -> object:
    port = open_file("with-input-from-file", filename, output=False, binary=False)
    return _with_port(current_input_port, port, thunk)


@primitive("with-output-to-file", 2)
def with_output_to_file(filename: object, thunk: object) -> object:
    port = open_file("with-output-to-file", filename, output=True, binary=False)
    return _with_port(current_output_port, port, thunk)
