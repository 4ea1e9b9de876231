"""Starting installed node executables and reading their resource use (benchmarks, main job)."""
import os
import signal
import subprocess
from pathlib import Path

from ament_index_python.packages import get_package_prefix


def installed_executable(name: str) -> Path:
    """Path of `lib/avar_ros/<name>` in the install tree that holds this package."""
    return Path(get_package_prefix('avar_ros')) / 'lib' / 'avar_ros' / name


def start_node(name: str, ros_args=(), log_path=None, env=None) -> subprocess.Popen:
    """Start an installed node executable with `--ros-args ros_args`, output to `log_path`."""
    command = [str(installed_executable(name))]
    if ros_args:
        command += ['--ros-args', *ros_args]
    out = open(log_path, 'w') if log_path else subprocess.DEVNULL
    return subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT,
                            env=dict(os.environ, PYTHONUNBUFFERED='1', **(env or {})))


def stop_node(process: subprocess.Popen, timeout: float = 10.0) -> int:
    """Ctrl-C the process, kill it if it does not end within `timeout` s; return its exit code."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of process `pid` so far, in seconds."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def resident_mb(pid: int) -> float:
    """Resident memory (VmRSS) of process `pid` in MB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024
    raise ValueError(f'no VmRSS for pid {pid}')
