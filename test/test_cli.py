"""The `treadgait` command line: a command builds (and imports) only its own subcommand."""
from __future__ import annotations

import subprocess
import sys

import pytest

from treadgait_ros.cli.main import SUBCOMMANDS, command_module, main


@pytest.mark.parametrize("argv, module", [
    (["predict", "--belt-speed", "1.2"], "predict"),
    (["bag-validate", "run.mcap"], "bag_validate"),
    (["model-check"], "model_check"),
    (["--help"], None),
    (["predikt"], None),
    ([], None),
])
def test_the_first_word_names_the_module(argv, module):
    assert command_module(argv) == module


def test_a_command_imports_only_its_own_module():
    """predict's parser alone leaves the bag libraries unimported; all parsers import them."""
    probe = ("import sys\nfrom treadgait_ros.cli.main import build_parser, command_module\n"
             "build_parser(command_module(['predict']))\n"
             "print(sorted(m for m in ('mcap', 'rosbags') if m in sys.modules))\n"
             "build_parser()\n"
             "print(sorted(m for m in ('mcap', 'rosbags') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "['mcap', 'rosbags']"]


def test_help_and_typos_still_list_every_command(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["predikt"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'predikt'" in err
    assert all(name.replace("_", "-") in err for name in SUBCOMMANDS)
