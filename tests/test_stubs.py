"""The native module's type stubs match the runtime (mypy.stubtest)."""

import subprocess
import sys


def test_stubs_match_the_native_module():
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "stragen._core"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stdout + out.stderr
