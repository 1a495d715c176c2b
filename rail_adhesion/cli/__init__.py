"""cli: the ``rail-adhesion`` verbs — parse the arguments, call one function, print.

``main`` (the parser and the exit codes), ``common`` (what every verb shares), one module per
verb: ``run``, ``replay``, ``report``, ``evaluate``, ``curves``, ``reindex``.
"""

import os
import signal
import sys

# Started as the console script, the verbs' imports take a second or more: a SIGINT or
# SIGTERM then ends the command with one line and exit 130 (nothing has been written yet)
# rather than a traceback out of whichever import it hit. main() takes over once it runs.
STARTING_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _interrupted_while_starting(signum, frame) -> None:
    os.write(2, b"rail-adhesion: interrupted while starting (nothing written)\n")
    os._exit(130)


if os.path.basename(sys.argv[0] if sys.argv else "") == "rail-adhesion":
    for _sig in STARTING_SIGNALS:
        if signal.getsignal(_sig) in (signal.default_int_handler, signal.SIG_DFL):
            signal.signal(_sig, _interrupted_while_starting)
