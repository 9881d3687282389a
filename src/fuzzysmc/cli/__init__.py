"""The ``fuzzysmc`` command line (the console script ``fuzzysmc.cli:main``)."""

from fuzzysmc.cli.core import CLIError, build_parser, main

__all__ = ["CLIError", "build_parser", "main"]
