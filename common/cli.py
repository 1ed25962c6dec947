"""The one error path of every bondwave command line.

==========  ===================================================================
exit 0      success
exit 1      the run failed (a named run error such as an unstable time step); no output
exit 2      refused: bad command line, config, input file or output target; no output
exit 3      an unexpected error: a bug to report (the traceback follows that line)
exit 130    interrupted (Ctrl-C / SIGINT); exit 143 terminated (SIGTERM); no output
==========  ===================================================================

Named errors print one paragraph ("prog: error: <field or file> = <value>: must be
<allowed>") and no traceback.
"""
from __future__ import annotations

import signal
import sys
import traceback
import warnings

from .errors import NamedError
from .warn import InputWarning

EXIT_FAILED, EXIT_REFUSED, EXIT_BUG, EXIT_INT, EXIT_TERM = 1, 2, 3, 130, 143


class Interrupted(BaseException):
    """SIGINT/SIGTERM with a note of where the run stopped (a BaseException, like
    KeyboardInterrupt, so that ``except Exception`` does not swallow it)."""

    def __init__(self, where: str = "", status: int = EXIT_INT):
        super().__init__(where)
        self.where, self.status = where, status


def _terminate(signum, frame):
    raise Interrupted("", EXIT_TERM)


def guard(fn, prog: str, failures=()) -> int:
    """Run ``fn()`` (returning an exit status) under the error policy above.

    ``failures``: extra exception classes that are named run failures (exit 1).
    """
    # A file-size limit (RLIMIT_FSIZE) would otherwise kill the process with SIGXFSZ in the
    # middle of a write; ignored, the write fails with EFBIG and is reported as "no space".
    saved = {}
    wanted = [(signal.SIGTERM, _terminate)]
    if hasattr(signal, "SIGXFSZ"):
        wanted.append((signal.SIGXFSZ, signal.SIG_IGN))
    for sig, handler in wanted:
        try:
            saved[sig] = signal.signal(sig, handler)
        except ValueError:          # not the main thread: keep the process's handlers
            pass
    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, InputWarning):
            print(f"{prog}: warning: {message}", file=sys.stderr)
        else:
            print(warnings.formatwarning(message, category, filename, lineno, line),
                  file=sys.stderr, end="")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", InputWarning)
            warnings.showwarning = show
            return _guarded(fn, prog, failures)
    finally:
        for sig, handler in saved.items():
            signal.signal(sig, handler)


def _guarded(fn, prog, failures) -> int:
    try:
        return fn()
    except BrokenPipeError:
        # the reader of our output went away (`python -m dem validate cfg.yaml | head`): not a
        # bug; stop writing (and keep Python from complaining at exit about the closed pipe)
        import os
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0
    except NamedError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_REFUSED
    except tuple(failures) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except (KeyboardInterrupt, Interrupted) as exc:
        status = getattr(exc, "status", EXIT_INT)
        what = "terminated (SIGTERM)" if status == EXIT_TERM else "interrupted (SIGINT)"
        where = getattr(exc, "where", "")
        print(f"{prog}: {what}{' ' + where if where else ''}; no output was written",
              file=sys.stderr)
        return status
    except Exception:  # noqa: BLE001 - the one place that turns a bug into a report
        print(f"{prog}: internal error: this is a bug in bondwave, please report it with the "
              "command, the config and the traceback below", file=sys.stderr)
        traceback.print_exc()
        return EXIT_BUG
