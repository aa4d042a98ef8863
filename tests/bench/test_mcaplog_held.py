"""The writer's held batch (review of the `loopfast` merge): a signal between a message's count
and its hold, a chunk closed by time while its messages are held, an unhashable alarm."""

from __future__ import annotations

import shutil
import signal

import pytest

from bench.mcaplog import RunLogWriter, Topic, read_run, recover_partial
from bench.mcaplog.encoding import encode_message
from bench.mcaplog.fast import AWARENESS_NUMBERS, AwarenessEncoder
from bench.mcaplog.protobuf import encode_state


def _state(t: float) -> tuple[float, ...]:
    return (t,) + (1.0,) * 13


class _CountsUnderFire(dict):
    """message_counts that raises SIGINT right after the 30th message is counted."""

    def __setitem__(self, key, value):
        super().__setitem__(key, value)
        if value == 30:
            signal.raise_signal(signal.SIGINT)  # the handler runs here, before the hold


@pytest.mark.parametrize("later", [True, False])
def test_a_signal_right_after_a_message_is_counted_leaves_the_count_that_of_the_file(
        tmp_path, default_handlers, later):
    path = tmp_path / "run.mcap"
    log = RunLogWriter(path, scenario="race", seed=1).open()
    log.write_encoded(Topic.STATE.value, 0.0, encode_state(_state(0.0)))
    log.message_counts = _CountsUnderFire(log.message_counts)
    with pytest.raises(KeyboardInterrupt):
        for i in range(1, 100):
            t = i / 10
            if later:
                log.write_later(Topic.STATE.value, t, encode_state, (_state(t),))
            else:
                log.write_encoded(Topic.STATE.value, t, encode_state(_state(t)))
    with read_run(log.path) as run:
        assert run.status == "interrupted"
        assert run.metadata["run_end"]["messages"] == "30"
        assert len(run.topic(Topic.STATE)) == 30  # the counted message went in whole


def test_a_chunk_closed_by_time_is_on_disk_while_later_messages_are_held(tmp_path):
    log = RunLogWriter(tmp_path / "k.mcap", scenario="k", seed=1, flush_interval_s=1.0).open()
    try:
        for i in range(25):  # 2.5 s at 10 Hz: the chunks [0, 1) and [1, 2) are complete
            t = i / 10
            log.write_later(Topic.STATE.value, t, encode_state, (_state(t),))
        log._file.flush()
        copy = tmp_path / "killed.mcap.partial"
        shutil.copy(log.partial_path, copy)  # what a SIGKILL would leave now
        assert len(recover_partial(copy).topic(Topic.STATE)) == 20  # as when none was held
    finally:
        log.close()


def test_the_awareness_encoder_takes_encode_message_for_an_unhashable_alarm():
    message = {**{k: 1.0 for k in AWARENESS_NUMBERS}, "alarms": [["nested"], {"a": 1}]}
    assert AwarenessEncoder().encode(message) == encode_message(Topic.AWARENESS, message)
