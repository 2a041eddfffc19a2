"""A local Ray started by cc-drake ends with its driver, even a driver killed with SIGKILL
(without the reaper Ray's dashboard and runtime-env agents stayed for about a minute)."""

import os
import signal
import subprocess
import sys
import time

import pytest

from cc_drake.rollout.ray_reaper import alive, ray_processes_of

pytest.importorskip("ray")

DRIVER = """
import time
from cc_drake.rollout import RaySession
with RaySession(num_cpus=1) as ray:
    @ray.remote
    def one():
        return 1
    assert ray.get(one.remote()) == 1
    print("ready", flush=True)
    time.sleep(600)
"""


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="the reaper reads /proc")
def test_a_killed_drivers_ray_processes_end_within_seconds():
    driver = subprocess.Popen([sys.executable, "-c", DRIVER], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert driver.stdout.readline().strip() == "ready"
        time.sleep(1.5)  # the reaper polls every 0.5 s
        ray_processes = ray_processes_of(driver.pid)
        assert len(ray_processes) >= 3  # gcs_server, raylet, a worker, the agents ...
        os.kill(driver.pid, signal.SIGKILL)
        driver.wait(timeout=10)
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline:
            left = [pid for pid, start in ray_processes.items() if alive(pid, start)]
            if not left:
                break
            time.sleep(0.2)
        assert not left, f"Ray processes {left} outlived their driver by 15 s"
    finally:
        driver.kill()
