"""The launch file names installed executables and parameter files that match their nodes.

`ros2 launch` is not on PyPI, so the launch description itself cannot run here; what it names can.
"""
import importlib
import importlib.metadata
import importlib.util

import yaml
from ros_harness import CONFIG, executable, ROOT


def load_launch_module():
    path = ROOT / 'launch' / 'avar.launch.py'
    spec = importlib.util.spec_from_file_location('avar_launch', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_launch_file_names_installed_executables_and_their_parameter_files():
    module = load_launch_module()
    entries = list(module.PIPELINE) + [module.SIMULATOR]
    assert [e for e, _ in entries] == ['pose_refiner_node', 'vision_node', 'audio_node',
                                       'fusion_node', 'markers_node', 'sensor_sim_node']
    for exe, config in entries:
        executable(exe)
        assert (ROOT / 'install' / 'avar_ros' / 'share' / 'avar_ros' / 'config' / config).is_file()
        (entry,) = importlib.metadata.entry_points(group='console_scripts', name=exe)
        module = importlib.import_module(entry.module)
        in_yaml = list(yaml.safe_load((CONFIG / config).read_text()))
        assert in_yaml == [f'/{module.NODE_NAME}'], (exe, config)
