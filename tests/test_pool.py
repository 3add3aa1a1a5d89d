"""The local process pools (ctrt_sim._pool): stopping a pool at once never hangs, even
when a worker is stopped in the middle of sending its result."""

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import struct, sys, time
    from concurrent.futures import ProcessPoolExecutor
    from ctrt_sim import _pool

    def half_a_result():
        # what a worker leaves when it is stopped while sending a large result: the
        # message's length, and only the start of the message
        f = sys._getframe()
        while "result_queue" not in f.f_locals:
            f = f.f_back
        f.f_locals["result_queue"]._writer._send(struct.pack("!i", 1 << 20) + b"x" * 100)
        time.sleep(60)

    if __name__ == "__main__":
        pool = ProcessPoolExecutor(1, mp_context=_pool.context(), initializer=_pool.worker_init)
        fut = pool.submit(half_a_result)
        time.sleep(2.0)  # the pool's thread is now reading the half-sent result
        t = time.perf_counter()
        _pool.close(pool, now=True)
        print(f"closed in {time.perf_counter() - t:.2f} s")
    """
)


def test_a_pool_stopped_while_a_worker_sends_its_result_closes(tmp_path):
    """Before the fix the pool's reader thread waited forever for the rest of the message
    (this process held the pipe open), and so did the close, and the interpreter's exit."""
    script = tmp_path / "half.py"
    script.write_text(SCRIPT)
    run = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=30, cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
    assert "closed in" in run.stdout
    assert float(run.stdout.split()[2]) < 10.0
