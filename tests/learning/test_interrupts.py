"""Ctrl-C in an episode waits for its end; a second one, or one outside, does not."""

import os
import signal

import pytest

from taskhier.learning.interrupts import EpisodeGuard


def ctrl_c() -> None:
    os.kill(os.getpid(), signal.SIGINT)


def test_a_ctrl_c_in_an_episode_is_raised_when_the_episode_ends() -> None:
    finished = []
    with EpisodeGuard() as guard, pytest.raises(KeyboardInterrupt), guard.episode():
        ctrl_c()
        finished.append("the rest of the episode")
    assert finished == ["the rest of the episode"] and not guard.torn
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler, "handler given back"


def test_a_second_ctrl_c_breaks_into_the_episode_and_tears_it() -> None:
    finished = []
    with EpisodeGuard() as guard, pytest.raises(KeyboardInterrupt), guard.episode():
        ctrl_c()
        ctrl_c()
        finished.append("never")
    assert finished == [] and guard.torn


def test_outside_an_episode_or_when_disabled_ctrl_c_is_at_once() -> None:
    with EpisodeGuard() as guard, pytest.raises(KeyboardInterrupt):
        ctrl_c()
    assert not guard.torn
    with EpisodeGuard(enabled=False) as off, pytest.raises(KeyboardInterrupt), off.episode():
        ctrl_c()
    assert not off.installed


def test_a_process_that_ignores_ctrl_c_keeps_ignoring_it() -> None:
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with EpisodeGuard() as guard, guard.episode():
            ctrl_c()
        assert not guard.installed
    finally:
        signal.signal(signal.SIGINT, previous)
