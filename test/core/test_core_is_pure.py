"""The core never imports rclpy: every algorithm runs and is tested without ROS."""
import pkgutil
import subprocess
import sys

import avar_ros.core


def test_core_modules_import_without_rclpy():
    modules = [m.name for m in pkgutil.walk_packages(avar_ros.core.__path__, 'avar_ros.core.')]
    code = ('import importlib, sys\n'
            f'for name in {modules!r}:\n'
            '    importlib.import_module(name)\n'
            'roots = {m.split(".")[0] for m in sys.modules}\n'
            'bad = sorted(roots & {"rclpy", "rosidl_runtime_py"})\n'
            'assert not bad, bad\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
