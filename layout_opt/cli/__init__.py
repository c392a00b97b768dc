"""Command-line interface: ``layout-opt COMMAND ...`` (see :mod:`layout_opt.cli.main`)."""
