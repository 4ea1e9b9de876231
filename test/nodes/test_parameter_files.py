"""Every node's config/<node>.yaml holds exactly its declared parameters and defaults.

The files are keyed `/**/<node>:`, so that they also reach the node in any namespace.
"""
import importlib
import pkgutil

import pytest
import yaml
from ros_harness import CONFIG

import avar_ros.nodes

NODE_MODULES = sorted(
    m.name for m in pkgutil.iter_modules(avar_ros.nodes.__path__) if m.name.endswith('_node'))


@pytest.mark.parametrize('module_name', NODE_MODULES)
def test_yaml_keys_and_defaults_equal_declared_parameters(module_name):
    module = importlib.import_module(f'avar_ros.nodes.{module_name}')
    path = CONFIG / f'{module.NODE_NAME}.yaml'
    document = yaml.safe_load(path.read_text())
    assert list(document) == [f'/**/{module.NODE_NAME}'], path
    in_yaml = document[f'/**/{module.NODE_NAME}']['ros__parameters']
    declared = {p.name: p.default for p in module.PARAMETERS}
    assert in_yaml == declared, path


@pytest.mark.parametrize('module_name', NODE_MODULES)
def test_every_parameter_has_a_description(module_name):
    module = importlib.import_module(f'avar_ros.nodes.{module_name}')
    assert all(len(p.description) > 10 for p in module.PARAMETERS)
