"""Long calls run without the GIL, and Ctrl-C (SIGINT) ends them as incomplete with
cairn.Interrupted, a KeyboardInterrupt carrying the incomplete result."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import cairn

# Long enough that a signal after a second finds it running: 232 M row states, 10-20 s on two
# cores (shapes/paper/square-08.shape, marker in a corner, has 20.7 M and can end within the second).
LONG = "shapes/squares-centre/square-08.shape"

CHILD = textwrap.dedent("""
    import json, signal, sys, cairn
    shape = cairn.Shape.from_file(sys.argv[1])
    print("ready", flush=True)
    try:
        {call}
        print(json.dumps({{"raised": None}}))
    except cairn.Interrupted as e:
        doc = e.result.to_dict()
        handler_back = signal.getsignal(signal.SIGINT) is signal.default_int_handler
        print(json.dumps({{"raised": type(e).__name__, "keyboard": isinstance(e, KeyboardInterrupt),
                          "verdict": doc.get("verdict"), "limit": doc.get("limit"),
                          "handler_back": handler_back}}), flush=True)
    # Python's own Ctrl-C is back: the next one is a plain KeyboardInterrupt.
    try:
        signal.raise_signal(signal.SIGINT)
        print("no KeyboardInterrupt")
    except KeyboardInterrupt as e:
        print("plain", type(e).__name__)
""")


def interrupt(call, path=LONG, delay=1.0):
    import json
    proc = subprocess.Popen([sys.executable, "-c", CHILD.format(call=call), path],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    lines = out.splitlines()
    assert lines[-1] == "plain KeyboardInterrupt", out + err
    return json.loads(lines[0])


def test_ctrl_c_ends_verify_as_incomplete_and_raises_keyboard_interrupt():
    got = interrupt("cairn.verify(shape, rules='row', engine='explicit', max_memory='1G')")
    assert got == {"raised": "Interrupted", "keyboard": True, "verdict": "incomplete",
                   "limit": "interrupted", "handler_back": True}


def test_ctrl_c_ends_simulate_as_incomplete():
    got = interrupt("cairn.simulate(shape, algorithm='2', runs=1000000)",
                    path="shapes/default.shape")
    assert got["raised"] == "Interrupted" and got["verdict"] == "incomplete"
    assert got["limit"] == "interrupted" and got["handler_back"]


def test_ctrl_c_ends_sweep_as_incomplete():
    got = interrupt("cairn.sweep(max_cells=16, rules='row')", path="shapes/default.shape")
    assert got["raised"] == "Interrupted" and got["verdict"] == "incomplete"
    assert got["limit"] == "interrupted" and got["handler_back"]


def test_a_call_does_not_hold_the_gil():
    # Half a second of search (time_limit), in another thread.
    shape = cairn.Shape.from_file(LONG)
    done = threading.Event()
    results = []

    def work():
        results.append(cairn.verify(shape, rules="row", engine="explicit", threads=1,
                                    time_limit=0.5))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert results[0].verdict == "incomplete" and results[0].limit == "time"
    # Holding the GIL, the call would have blocked this loop for its whole half second.
    assert ticks > 20
