"""The ``leobt`` command line: one module per command, registered in :mod:`leobt.cli.main`."""
