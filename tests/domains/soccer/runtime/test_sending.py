"""Ctrl-C while the simulator sends to its robot processes: held until the messages have
left whole, then delivered."""

import signal
import threading

import pytest
import zmq

from taskhier.domains.soccer.runtime.sending import whole_messages


def test_a_ctrl_c_inside_waits_for_the_block_then_interrupts() -> None:
    finished = False
    with pytest.raises(KeyboardInterrupt), whole_messages():
        signal.raise_signal(signal.SIGINT)
        finished = True
    assert finished
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_without_a_ctrl_c_nothing_is_raised_and_the_handler_is_put_back() -> None:
    with whole_messages():
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_ctrl_c_between_the_parts_of_a_message_no_longer_glues_it_to_the_next() -> None:
    context = zmq.Context()
    router = context.socket(zmq.ROUTER)
    router.setsockopt(zmq.LINGER, 0)
    port = router.bind_to_random_port("tcp://127.0.0.1")
    robots = []
    for name in (b"A1", b"A2"):
        dealer = context.socket(zmq.DEALER)
        dealer.setsockopt(zmq.IDENTITY, name)
        dealer.setsockopt(zmq.LINGER, 0)
        dealer.setsockopt(zmq.RCVTIMEO, 5000)
        dealer.connect(f"tcp://127.0.0.1:{port}")
        dealer.send(b"hello")
        router.recv_multipart()
        robots.append(dealer)
    try:
        with pytest.raises(KeyboardInterrupt), whole_messages():
            router.send(b"A1", zmq.SNDMORE)
            signal.raise_signal(signal.SIGINT)
            router.send(b'{"frame": 1}')
        router.send_multipart([b"A2", b"stop"])
        assert robots[0].recv_multipart() == [b'{"frame": 1}']
        assert robots[1].recv_multipart() == [b"stop"]
    finally:
        for sock in (*robots, router):
            sock.close()
        context.term()


def test_outside_the_main_thread_it_leaves_signals_alone() -> None:
    seen: list[object] = []

    def worker() -> None:
        with whole_messages():
            seen.append(signal.getsignal(signal.SIGINT))

    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    assert seen == [signal.default_int_handler]
