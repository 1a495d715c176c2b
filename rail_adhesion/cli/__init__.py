"""cli: the ``rail-adhesion`` verbs — parse the arguments, call one function, print.

``main`` (the parser and the exit codes), ``common`` (what every verb shares), one module per
verb: ``run``, ``replay``, ``report``, ``evaluate``, ``curves``, ``reindex``.
"""
