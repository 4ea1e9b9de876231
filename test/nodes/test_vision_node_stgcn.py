"""vision_node refuses an ST-GCN model file at start, on either backend, with a clear message."""
import numpy as np
import pytest
import torch
from ros_harness import CONFIG, NodeProcess

from avar_ros.core.vision.model_file import save_model, VisionModel
from avar_ros.core.vision.stgcn import build_stgcn, stgcn_config
from avar_ros.core.vision.torch_backend import network_arrays

pytestmark = pytest.mark.ros
PARAMS = ['--params-file', str(CONFIG / 'vision_classifier.yaml')]
CLASSES = ['sweep', 'wipe', 'cut', 'stir', 'roll', 'mix', 'peel']


@pytest.fixture(scope='module')
def stgcn_path(tmp_path_factory):
    """An ST-GCN model file of random weights (a valid file the node must still refuse)."""
    torch.manual_seed(0)
    config = stgcn_config()
    model = VisionModel(config=config, classes=CLASSES, n_frames=10, window_duration=2.0,
                        hop=2.0, is_3d=True, feature_mean=np.zeros(9, np.float32),
                        feature_std=np.ones(9, np.float32),
                        weights=network_arrays(build_stgcn(config, len(CLASSES))), arch='stgcn')
    path = tmp_path_factory.mktemp('stgcn') / 'stgcn_random.npz'
    save_model(path, model)
    return path


@pytest.mark.parametrize('backend', ['numpy', 'torch'])
def test_stgcn_model_stops_the_node_with_a_clear_message(domain_id, stgcn_path, backend):
    args = PARAMS + ['-p', f'model_path:={stgcn_path}', '-p', f'backend:={backend}']
    node = NodeProcess('vision_node', domain_id, args)
    node.process.wait(60)
    assert node.process.returncode == 1
    output = node.output()
    assert 'cannot start' in output and 'stgcn_random.npz' in output
    assert 'vision_node runs graph-network models (arch gn) only' in output
