"""threads has the command's bound, and a thread team the system cannot start is an InputError
naming --threads (as the command's exit 2), never a hang."""

import os
import subprocess
import sys
import textwrap

import pytest

import cairn


def test_threads_bound_is_the_commands():
    with pytest.raises(cairn.InputError) as info:
        cairn.sweep(3, threads=257)
    assert str(info.value) == "--threads: expected 0 to 256, not 257"
    assert cairn.sweep(3, threads=256).complete


def test_a_refused_thread_is_an_input_error():
    # In a child interpreter whose address space leaves room for a few thread stacks, not 256.
    script = textwrap.dedent("""
        import resource, sys
        import cairn
        resource.setrlimit(resource.RLIMIT_STACK, (8 << 20, 8 << 20))
        with open("/proc/self/statm") as f:
            mapped = int(f.read().split()[0]) * resource.getpagesize()
        resource.setrlimit(resource.RLIMIT_AS, (mapped + (64 << 20), resource.RLIM_INFINITY))
        try:
            cairn.sweep(5, threads=256)
        except cairn.InputError as e:
            print(e.file, "|", e.message)
            sys.exit(0)
        sys.exit(10)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    option, message = proc.stdout.strip().split(" | ")
    assert option == "--threads"
    assert message.startswith("could not start 256 threads: the system refused thread ")
