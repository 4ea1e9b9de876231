"""One entry point for every recording format: npz sequence, rosbag2 MCAP, OpenPose dir, bimacs."""
from pathlib import Path

from avar_ros.core.data.bimacs import read_bimacs_take
from avar_ros.core.data.openpose import read_openpose_dir
from avar_ros.core.data.rosbag import read_bag
from avar_ros.core.data.sequence import SkeletonSequence


def recording_kind(path) -> str:
    """Return 'npz', 'mcap', 'bimacs' or 'openpose' for a recording path.

    Raises:
        ValueError: the path is none of them.
    """
    path = Path(path)
    if path.is_file() and path.suffix == '.npz':
        return 'npz'
    if (path.is_file() and path.suffix == '.mcap') or (path.is_dir()
                                                       and any(path.glob('*.mcap'))):
        return 'mcap'
    if path.is_dir() and ((path / 'body_pose').is_dir() or any(path.glob('frame_*.json'))):
        return 'bimacs'
    if path.is_dir() and any(path.glob('*.json')):
        return 'openpose'
    raise ValueError(f'{path}: not a recording (.npz sequence, .mcap bag or rosbag2 directory, '
                     'OpenPose JSON directory or bimacs take)')


def load_recording(path, fps: float = 30.0, **options) -> SkeletonSequence:
    """Read any supported recording; `fps` applies to OpenPose dirs and bimacs takes.

    Further keyword options go to the format's reader (e.g. `unit_scale`, `activity`).
    """
    kind = recording_kind(path)
    if kind == 'npz':
        return SkeletonSequence.load(path)
    if kind == 'mcap':
        return read_bag(path)
    if kind == 'bimacs':
        return read_bimacs_take(path, fps=fps, **options)
    return read_openpose_dir(path, fps=fps, **options)
