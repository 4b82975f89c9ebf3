"""Shared pieces of the subcommands: exit codes, the one-line error, the parser."""

from __future__ import annotations

import argparse
import sys

EXIT_OK, EXIT_FOUND, EXIT_BAD_INPUT = 0, 1, 2


class CliError(Exception):
    """A one-line reason to print before exiting with EXIT_BAD_INPUT."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would exit 2 itself; keep one line
        self.print_usage(sys.stderr)
        raise CliError(message)
