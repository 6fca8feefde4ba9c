"""``sos-mj`` and ``python -m sos_mj``: the command line, with Ctrl-C covered while it loads.

:func:`sos_mj.cli.main` installs the CLI's own Ctrl-C and SIGTERM handlers, but only once
its module has loaded, and a signal before then ended as a KeyboardInterrupt traceback
from inside an import. Nothing has been written that early, so these handlers print the
CLI's one line for it and exit at once (130 for Ctrl-C, 143 for SIGTERM). A signal while
Python itself starts, before any code of this package runs, is Python's to report.
"""

import os
import signal
import sys

_LOADING = {
    signal.SIGINT: (b"interrupted: nothing was written\n", 130),
    signal.SIGTERM: (b"terminated: nothing was written\n", 128 + signal.SIGTERM),
}


def _while_loading(signum, frame) -> None:
    line, code = _LOADING[signum]
    os.write(2, line)
    os._exit(code)  # no cleanup is owed: nothing has started


def _set(handler) -> None:
    for signum in _LOADING:
        try:
            if signal.getsignal(signum) is not signal.SIG_IGN:  # a background job's Ctrl-C
                signal.signal(signum, handler)
        except ValueError:  # not the main thread: an embedding program keeps its own
            return


def main() -> int:
    _set(_while_loading)
    from sos_mj.cli import main as cli_main

    code = cli_main()
    _set(signal.SIG_IGN)  # finished: a signal while the interpreter exits changes nothing
    return code


if __name__ == "__main__":
    sys.exit(main())
