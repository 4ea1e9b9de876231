"""conf1..conf4: configuration checks, forward/backward, and the numpy path against torch."""
import subprocess
import sys

import numpy as np
import pytest
import torch
from vision_helpers import CLASSES, random_network

from avar_ros.core.vision.config import CONFIG_NAMES, parameter_shapes, resolve_config
from avar_ros.core.vision.numpy_model import conv_matrix, NumpyGraphNetwork, NumpyTabCNN
from avar_ros.core.vision.torch_backend import network_arrays


def test_configurations_inherit_and_differ_only_in_their_options():
    c1, c2, c3, c4 = (resolve_config(n) for n in CONFIG_NAMES)
    assert (c1['encoder'], c1['core'], c1['aggregation'], c1['decoder']) == (
        'nmlp', 'nmlp', 'avg', 'nmlp')
    assert c2['aggregation'] == 'sum' and c2['core'] == 'nmlp'
    assert c3['core'] == 'tabcnn' and c3['encoder'] == 'nmlp'
    assert (c4['encoder'], c4['core'], c4['decoder']) == ('tabcnn',) * 3
    assert c4['nmlp'] == c1['nmlp'] and c4['latent'] == c1['latent']


@pytest.mark.parametrize('overrides, message', [
    ({'aggregation': 'max'}, "aggregation='max'"),
    ({'core': 'gru'}, "core='gru'"),
    ({'steps': 0}, 'steps=0'),
    ({'tabcnn': {'side': 6}}, 'tabcnn.side=6'),
    ({'nmlp': {'dropout': 1.5}}, 'nmlp.dropout=1.5'),
], ids=['aggregation', 'block', 'steps', 'side', 'dropout'])
def test_invalid_option_is_refused_with_its_name_and_value(overrides, message):
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        resolve_config('conf1', overrides)


def test_unknown_configuration_name_is_refused():
    with pytest.raises(ValueError, match="unknown configuration 'conf9'"):
        resolve_config('conf9')


@pytest.mark.parametrize('conf', CONFIG_NAMES)
def test_every_configuration_runs_forward_and_backward(conf):
    torch.manual_seed(0)
    config, network = random_network(conf)
    network.train()
    outputs = network(torch.randn(4, 250, 9), torch.zeros(4, len(CLASSES)))
    assert len(outputs) == config['steps']
    assert all(o.shape == (4, len(CLASSES)) for o in outputs)
    sum(torch.nn.functional.cross_entropy(o, torch.arange(4)) for o in outputs).backward()
    grads = [p.grad for p in network.parameters()]
    assert all(g is not None and torch.isfinite(g).all() for g in grads)
    assert sum(float(g.abs().sum()) for g in grads) > 0


@pytest.mark.parametrize('conf', CONFIG_NAMES)
def test_weight_names_and_shapes_follow_the_configuration(conf):
    config, network = random_network(conf)
    shapes = {k: v.shape for k, v in network_arrays(network).items()}
    assert shapes == parameter_shapes(config, len(CLASSES))


@pytest.mark.parametrize('steps', [1, 3])
def test_message_passing_steps_is_a_parameter(steps):
    _, network = random_network('conf1', steps=steps)
    assert len(network(torch.randn(2, 150, 9), torch.zeros(2, len(CLASSES)))) == steps


@pytest.mark.parametrize('conf', CONFIG_NAMES)
def test_numpy_path_matches_torch_to_float_tolerance(conf):
    config, network = random_network(conf, seed=3)
    nodes = torch.randn(5, 250, 9) * 1.5
    globals_ = torch.zeros(5, len(CLASSES))
    with torch.no_grad():
        expected = [o.numpy() for o in network(nodes, globals_)]
    got = NumpyGraphNetwork(config, len(CLASSES), network_arrays(network))(
        nodes.numpy(), globals_.numpy())
    assert len(got) == len(expected)
    for e, g in zip(expected, got):
        np.testing.assert_allclose(g, e, rtol=1e-4, atol=1e-4 * float(np.abs(e).max()))
    assert float(np.abs(expected[-1]).max()) > 1e-3  # a real comparison, not of zeros


@pytest.mark.parametrize('conf', ['conf1', 'conf3'])
def test_folded_layer_norms_match_torch_with_negative_and_zero_gains(conf):
    config, network = random_network(conf, seed=4, nmlp={'layers': 2})
    generator = torch.Generator().manual_seed(5)
    with torch.no_grad():
        for module in network.modules():
            if isinstance(module, torch.nn.LayerNorm):
                module.weight.copy_(torch.randn(module.weight.shape, generator=generator))
                module.weight[::7] = 0.0
                module.bias.copy_(torch.randn(module.bias.shape, generator=generator))
        nodes = torch.randn(3, 250, 9)
        globals_ = torch.zeros(3, len(CLASSES))
        expected = [o.numpy() for o in network(nodes, globals_)]
    got = NumpyGraphNetwork(config, len(CLASSES), network_arrays(network))(
        nodes.numpy(), globals_.numpy())
    for e, g in zip(expected, got):
        np.testing.assert_allclose(g, e, rtol=1e-4, atol=1e-4 * float(np.abs(e).max()))


def test_numpy_path_and_classifier_never_import_torch():
    code = ('import sys\n'
            'import avar_ros.core.vision.classifier, avar_ros.core.vision.numpy_model\n'
            'import avar_ros.core.vision.model_file, avar_ros.core.vision.window\n'
            'assert "torch" not in sys.modules\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_unrolled_convolution_and_pool_are_conv2d_and_max_pool2d():
    torch.manual_seed(0)
    side, c_in, c_out = 4, 3, 5
    images, kernel = torch.randn(6, c_in, side, side), torch.randn(c_out, c_in, 3, 3)
    expected = torch.nn.functional.max_pool2d(
        torch.nn.functional.conv2d(images, kernel, padding=1), 2)
    rows = images.permute(0, 2, 3, 1).reshape(6, -1).numpy()  # channels-last (y, x, c)
    got = NumpyTabCNN._pool(rows @ conv_matrix(kernel.numpy(), side), side, c_out)
    np.testing.assert_allclose(got, expected.permute(0, 2, 3, 1).reshape(6, -1).numpy(),
                               rtol=1e-5, atol=1e-5)


def test_tabcnn_expands_and_pools_the_first_two_convolutions():
    _, network = random_network('conf3')
    block = network.core_node
    image = torch.relu(block.expand(torch.randn(2, block.expand.in_features)))
    widths = [image.shape[1]]
    for layer in block.convs:
        image = layer(image)
        widths.append(image.shape[1])
    assert widths == [64, 8 * 4 * 4, 8 * 2 * 2, 8 * 2 * 2]


def test_tabcnn_passes_back_a_gradient_comparable_to_an_nmlp():
    # With torch's default initialisation a TabCNN passed back 0.17-0.33 of an NMLP's input
    # gradient; conf3 stacks three of them and stayed at chance. He initialisation: 0.5-0.9.
    from avar_ros.core.vision.blocks import NMLP, TabCNN
    torch.manual_seed(0)
    ratios = []
    for size_in in (66, 160, 864):
        x = torch.randn(256, size_in)
        passed = []
        for block in (NMLP(size_in, 32), TabCNN(size_in, 32)):
            block.eval()
            x_in = x.clone().requires_grad_()
            out = block(x_in)
            grad_out = torch.randn_like(out)
            out.backward(grad_out)
            passed.append(float(x_in.grad.norm() / grad_out.norm()))
        ratios.append(passed[1] / passed[0])
    assert np.mean(ratios) > 0.45, ratios


@pytest.mark.parametrize('conf', CONFIG_NAMES)
def test_the_window_reaches_the_output_at_initialisation(conf):
    # Across-window std / mean |value| of the latent global after the last step, at init: conf1
    # 0.38, conf3 / conf4 0.03-0.05 before the TabCNN's skip map (they sat at chance for 7 and
    # 20 epochs), 0.20-0.21 with it (docs/vision_search/window_reach_probe.py).
    _, network = random_network(conf)
    torch.manual_seed(1)
    with torch.no_grad():
        latent = network.latent_globals(torch.randn(16, 250, 9), torch.zeros(16, len(CLASSES)))
    assert float(latent[-1].std(0).mean() / latent[-1].abs().mean()) > 0.15


def test_tabcnn_is_its_skip_map_when_the_convolution_path_is_silent():
    from avar_ros.core.vision.blocks import TabCNN
    torch.manual_seed(0)
    block = TabCNN(20, 32).eval()
    with torch.no_grad():
        block.out.weight.zero_()
        block.out.bias.zero_()
        x = torch.randn(7, 20)
        np.testing.assert_allclose(block(x).numpy(), (x @ block.skip.weight.T).numpy(),
                                   rtol=1e-6, atol=1e-6)
