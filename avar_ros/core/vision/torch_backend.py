"""Moving weights between the torch network and model-file arrays; the torch inference backend."""
from typing import Dict, List, Mapping

import numpy as np
import torch

from avar_ros.core.vision.graph_network import EncodeProcessDecode, build_network
from avar_ros.core.vision.model_file import VisionModel


def network_arrays(network: torch.nn.Module) -> Dict[str, np.ndarray]:
    """Return the network's weights and BatchNorm statistics as float32 arrays.

    BatchNorm's `num_batches_tracked` counter is left out: it plays no part in inference.
    """
    return {name: value.detach().cpu().numpy().astype(np.float32).copy()
            for name, value in network.state_dict().items()
            if not name.endswith('num_batches_tracked')}


def load_arrays(network: torch.nn.Module, weights: Mapping[str, np.ndarray]) -> None:
    """Copy model-file arrays into `network` (every weight must be present)."""
    state = network.state_dict()
    for name in state:
        if not name.endswith('num_batches_tracked'):
            state[name] = torch.from_numpy(np.asarray(weights[name]).copy())
    network.load_state_dict(state)


class TorchNetwork:
    """Eval-mode torch network of a model file, called like `NumpyGraphNetwork`."""

    def __init__(self, model: VisionModel):
        """Build the network and load the weights."""
        torch.set_num_threads(1)
        self.network: EncodeProcessDecode = build_network(model.config, len(model.classes))
        load_arrays(self.network, model.weights)
        self.network.eval()

    def __call__(self, nodes: np.ndarray, globals_: np.ndarray) -> List[np.ndarray]:
        """Return the decoded logits after each step as numpy arrays."""
        with torch.no_grad():
            outputs = self.network(torch.from_numpy(np.array(nodes, np.float32)),
                                   torch.from_numpy(np.array(globals_, np.float32)))
        return [o.numpy() for o in outputs]

    def latent_globals(self, nodes: np.ndarray, globals_: np.ndarray) -> List[np.ndarray]:
        """Return the (B, d) latent global after each step as numpy arrays."""
        with torch.no_grad():
            outputs = self.network.latent_globals(
                torch.from_numpy(np.array(nodes, np.float32)),
                torch.from_numpy(np.array(globals_, np.float32)))
        return [o.numpy() for o in outputs]

    def decode(self, latent_global: np.ndarray) -> np.ndarray:
        """Map (B, d) latent globals to (B, num_classes) logits."""
        with torch.no_grad():
            return self.network.decoder(
                torch.from_numpy(np.array(latent_global, np.float32))).numpy()
