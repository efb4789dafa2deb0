"""
Strict JSON in, atomic JSON out.

Reading never executes anything and accepts plain JSON only: no NaN or Infinity, a size
limit and a nesting limit, so that a hostile document gets a clear error instead of a
traceback. Writing goes to a temporary file in the same directory, then `os.replace`, so a
reader (or a crash) never sees half a file.
"""

import json
import math
import os
import tempfile

MAX_BYTES = 16 * 1024 * 1024
MAX_DEPTH = 64


class JsonError(ValueError):
    """A document that is not acceptable JSON; the message says where and why."""


class _NonFinite:
    def __init__(self, text):
        self.text = text


def _find_problem(value, path='$', depth=0):
    """Return (path, reason) of the first non-finite number or over-deep nesting, or None."""
    if depth > MAX_DEPTH:
        return path, f'nesting is deeper than {MAX_DEPTH} levels'
    if isinstance(value, _NonFinite):
        return path, f'{value.text} is not a finite number'
    if isinstance(value, float) and not math.isfinite(value):
        return path, f'{value} is not a finite number'
    if isinstance(value, dict):
        for key, item in value.items():
            found = _find_problem(item, f'{path}.{key}', depth + 1)
            if found:
                return found
    elif isinstance(value, list):
        for index, item in enumerate(value):
            found = _find_problem(item, f'{path}[{index}]', depth + 1)
            if found:
                return found
    return None


def check_plain(value):
    """Raise JsonError if a parsed value has a non-finite number or is nested too deeply."""
    found = _find_problem(value)
    if found:
        raise JsonError(f'{found[0]}: {found[1]}')


def parse_json(text):
    """Parse JSON text strictly; raise JsonError with the place of the first problem."""
    if isinstance(text, bytes):
        try:
            text = text.decode('utf-8')
        except UnicodeDecodeError as error:
            raise JsonError(f'not UTF-8 text: {error}') from None
    if not isinstance(text, str):
        raise JsonError('a JSON document must be text')
    if len(text) > MAX_BYTES:
        raise JsonError(f'the document is larger than {MAX_BYTES} bytes')
    try:
        value = json.loads(text, parse_constant=_NonFinite)
    except RecursionError:
        raise JsonError(f'nesting is deeper than {MAX_DEPTH} levels') from None
    except json.JSONDecodeError as error:
        raise JsonError(f'not valid JSON: {error.msg} at line {error.lineno} column '
                        f'{error.colno}') from None
    try:
        check_plain(value)
    except RecursionError:
        raise JsonError(f'nesting is deeper than {MAX_DEPTH} levels') from None
    return value


def read_json(path):
    """Read and strictly parse a JSON file; raise JsonError (also for I/O problems)."""
    try:
        if os.path.getsize(path) > MAX_BYTES:
            raise JsonError(f'{path}: larger than {MAX_BYTES} bytes')
        with open(path, 'rb') as stream:
            data = stream.read()
    except OSError as error:
        raise JsonError(f'cannot read {path}: {error.strerror}') from None
    try:
        return parse_json(data)
    except JsonError as error:
        raise JsonError(f'{path}: {error}') from None


def write_text_atomic(path, text):
    """Write text to path atomically (temporary file, fsync, rename)."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=directory, prefix='.tmp-',
                                         suffix=os.path.basename(path))
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp makes 0600; keep the usual mode
        with os.fdopen(handle, 'w') as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def write_json_atomic(path, value):
    """Write a value as indented JSON, atomically; refuses NaN and infinity."""
    write_text_atomic(path, json.dumps(value, indent=2, allow_nan=False) + '\n')
