"""The sweep's progress line counts no more cases running than are left.

Symptom: "85/85 cases done, 13 running" on 2 workers. Cause: `running` is polled from
the scheduler once a second and counts whole batches, so the last poll before the end
still held batches that had finished. Fix: `Progress` shows at most the cases left."""

import io

from hydromuscle_sweep.progress import Progress


def test_a_finished_sweep_has_nothing_running():
    out = io.StringIO()
    p = Progress(5, stream=out)
    p.set_running(13)
    p.advance(3, 0)
    p.advance(2, 0)
    lines = out.getvalue().splitlines()
    assert "3/5 cases done, 0 failed, 2 running" in lines[0], lines
    assert "5/5 cases done, 0 failed, 0 running" in lines[-1], lines
