"""rlnav.load_policy's errors (rlnav/policies.py; issue 28): a controller's name says that
controllers have no file and are used by name in rlnav.evaluate / rlnav.run_episodes, and every
miss names where the file was looked for."""

import os
import re

import pytest

import rlnav
from rlnav import _rlnav


@pytest.fixture
def in_tmp(tmp_path):
    before = os.getcwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(before)


@pytest.mark.parametrize("name", ["apf", "dwa", "go-to-goal", "follow", "random"])
def test_a_controller_name_says_controllers_go_by_name_to_evaluate(name, in_tmp):
    with pytest.raises(ValueError) as caught:
        rlnav.load_policy(name)
    message = str(caught.value)
    assert message.startswith(f"load_policy: '{name}' is the name of a classical controller, "
                              f"not a policy file")
    assert "rlnav.evaluate or rlnav.run_episodes" in message
    assert f"rlnav.evaluate(scenario, '{name}')" in message
    assert f"(controllers: {_rlnav.controller_names()})" in message
    # where the file was looked for: the current directory and the shipped models
    assert str(in_tmp) in message and str(rlnav.model_directory()) in message
    assert isinstance(caught.value.__cause__, ValueError)


def test_what_the_message_advises_works():
    assert rlnav.evaluate("leader_train", "apf", episodes=1)["episodes"] == 1
    assert len(rlnav.run_episodes("navigation", "apf", episodes=1)) == 1


def test_another_missing_file_keeps_the_core_message(in_tmp):
    with pytest.raises(ValueError) as caught:
        rlnav.load_policy("no_such.policy")
    message = str(caught.value)
    assert "controller" not in message
    assert "'no_such.policy'" in message
    assert str(in_tmp) in message and str(rlnav.model_directory()) in message


def test_the_current_directory_is_called_so(in_tmp):
    with pytest.raises(ValueError) as caught:
        rlnav.load_policy("no_such.policy")
    message = str(caught.value)
    assert "scenario" not in message
    assert re.search(rf"'{re.escape(str(in_tmp / 'no_such.policy'))}' \(relative to the "
                     rf"current directory\)", message)
