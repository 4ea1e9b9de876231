"""Where the package's data files are: share/avar_ros of the install tree (config, models...)."""
from pathlib import Path

SOURCE_ROOT = Path(__file__).resolve().parents[2]


def share_path(*parts) -> Path:
    """Return a path inside the installed share/avar_ros, or the source tree when not installed.

    Args:
        parts: path components below share/avar_ros, e.g. ('config', 'activities.yaml').
    """
    try:
        from ament_index_python.packages import get_package_share_directory, PackageNotFoundError
    except ImportError:
        return SOURCE_ROOT.joinpath(*parts)
    try:
        return Path(get_package_share_directory('avar_ros'), *parts)
    except PackageNotFoundError:
        return SOURCE_ROOT.joinpath(*parts)
