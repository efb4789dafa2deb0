"""
Strict JSON in, atomic JSON out.

Reading never executes anything and accepts plain JSON only: no NaN or Infinity, a size
limit in bytes (counted as read, so a device or a pipe cannot feed it for ever) and a nesting
limit, so that a hostile document gets a clear error instead of a traceback. Writing goes
to a temporary file in the same directory, then `os.replace`, so a reader (or a crash) never
sees half a file.
"""

import json
import math
import os
import stat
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


def _is_plain(value, depth=0):
    # `_find_problem` without the paths, which cost most of its time on a big document: the
    # common answer (nothing wrong) comes several times faster, and a problem is then placed
    # by `_find_problem`. Exact types only (what json.loads makes); anything else is asked
    # of `_find_problem` itself.
    if depth > MAX_DEPTH:
        return False
    kind = type(value)
    if kind is float:
        return math.isfinite(value)
    if kind is list:
        for item in value:
            if type(item) is float:
                if not math.isfinite(item):
                    return False
            elif not _is_plain(item, depth + 1):
                return False
        return True
    if kind is dict:
        return all(_is_plain(item, depth + 1) for item in value.values())
    if kind in (int, str, bool, type(None)):
        return True
    return _find_problem(value, depth=depth) is None


def check_plain(value):
    """Raise JsonError if a parsed value has a non-finite number or is nested too deeply."""
    if _is_plain(value):
        return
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
    # The limit is on bytes: a character of UTF-8 takes up to four.
    if len(text) > MAX_BYTES or len(text.encode('utf-8', 'surrogatepass')) > MAX_BYTES:
        raise JsonError(f'the document is larger than {MAX_BYTES} bytes')
    try:
        value = json.loads(text, parse_constant=_NonFinite)
    except RecursionError:
        raise JsonError(f'nesting is deeper than {MAX_DEPTH} levels') from None
    except json.JSONDecodeError as error:
        raise JsonError(f'not valid JSON: {error.msg} at line {error.lineno} column '
                        f'{error.colno}') from None
    except ValueError as error:  # an integer beyond Python's digit limit
        raise JsonError(f'not acceptable JSON: {error}') from None
    try:
        check_plain(value)
    except RecursionError:
        raise JsonError(f'nesting is deeper than {MAX_DEPTH} levels') from None
    return value


def read_limited(path, limit, error=JsonError):
    """
    Return the bytes of a regular file of at most `limit` bytes; raise `error` otherwise.

    The limit is counted on what is read, not on the size the file reports (0 for a device
    or a pipe); a file that is not regular (a device, a pipe, a directory) is refused, since
    it may never end.
    """
    try:
        # Non-blocking open: opening a pipe with no writer would otherwise wait for ever;
        # the flag changes nothing for the regular file that is read.
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        with os.fdopen(descriptor, 'rb') as stream:
            if not stat.S_ISREG(os.fstat(stream.fileno()).st_mode):
                raise error(f'{path}: not a regular file')
            data = stream.read(limit + 1)
    except OSError as problem:
        raise error(f'cannot read {path}: {problem.strerror or problem}') from None
    if len(data) > limit:
        raise error(f'{path}: larger than {limit} bytes')
    return data


def read_json(path):
    """Read and strictly parse a JSON file; raise JsonError (also for I/O problems)."""
    data = read_limited(path, MAX_BYTES)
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
    except BaseException as error:
        if os.path.exists(temporary):
            os.unlink(temporary)  # nothing half written is left behind
        if isinstance(error, OSError) and error.filename in (None, temporary):
            # A failed write names no file (or the temporary one): name the one meant.
            raise OSError(error.errno, error.strerror, path) from None
        raise


def write_json_atomic(path, value):
    """Write a value as indented JSON, atomically; refuses NaN and infinity."""
    write_text_atomic(path, json.dumps(value, indent=2, allow_nan=False) + '\n')


def schema_message(error, limit=300, quoted=60):
    """
    Return a JSON Schema error's message within `limit` characters.

    The message quotes the value it refuses first ("[0.0, ...] is too short"): that quote is
    cut to `quoted` characters so the reason after it always shows.
    """
    message = error.message
    value = repr(error.instance)
    if len(value) > quoted and message.startswith(value):
        message = value[:quoted] + '...' + message[len(value):]
    return message if len(message) <= limit else message[:limit] + '...'
