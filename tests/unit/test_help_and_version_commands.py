"""``labelimg-rel --version`` prints the version and ``labelimg-rel help [COMMAND]`` prints the
same help as ``--help``: a newcomer's first two tries, which said "unrecognized arguments:
--version" and "unknown command 'help'" (exit 2 both)."""

import subprocess
import sys

import pytest

from labelimg_rel import __version__, cli


def test_version_prints_the_version():
    run = subprocess.run([sys.executable, "-m", "labelimg_rel", "--version"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == f"labelimg-rel {__version__}"


@pytest.mark.parametrize("words", [[], ["export"], ["poses", "check"], ["stats"]])
def test_help_command_prints_the_help(words, capsys):
    with pytest.raises(SystemExit) as exit_help:  # argparse's --help exits 0
        cli.main([*words, "--help"])
    assert exit_help.value.code == 0
    expected = capsys.readouterr().out
    try:
        code = cli.main(["help", *words])
    except SystemExit as done:
        code = done.code
    assert code == 0
    assert capsys.readouterr().out == expected


def test_help_of_a_mistyped_command_names_the_nearest(capsys):
    assert cli.main(["help", "exprt"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("labelimg-rel: unknown command 'exprt' (did you mean export?)")
    assert err.count("\n") == 1
