"""scripts/env.sh: loopback-only Fast DDS by default, the machine's own with AVAR_DDS=network."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROFILE = str(ROOT / 'config' / 'fastdds_localhost.xml')
SHOWN = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE',
         'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_STATIC_PEERS', 'RMW_IMPLEMENTATION')
UNSET = '<unset>'
USER = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'ROS_STATIC_PEERS': '192.168.1.7;robot-arm'}


def sourced(script: str, **env) -> dict:
    """Run `script` (it sources env.sh) in a fresh bash; return the DDS variables it leaves."""
    base = {k: v for k, v in os.environ.items() if k not in SHOWN and k != 'AVAR_DDS'}
    show = ''.join(f'echo "{k}=${{{k}-{UNSET}}}"; ' for k in SHOWN)
    result = subprocess.run(['bash', '-c', f'set -eu; {script}; {show}'], cwd=ROOT,
                            env=dict(base, **env), capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return dict(line.split('=', 1) for line in result.stdout.splitlines() if '=' in line)


def test_default_loads_the_loopback_profile_and_unsets_the_discovery_variables():
    shown = sourced('source scripts/env.sh', **USER)
    assert shown['FASTRTPS_DEFAULT_PROFILES_FILE'] == shown['FASTDDS_DEFAULT_PROFILES_FILE'] \
        == PROFILE
    assert shown['ROS_AUTOMATIC_DISCOVERY_RANGE'] == shown['ROS_STATIC_PEERS'] == UNSET
    assert shown['RMW_IMPLEMENTATION'] == 'rmw_fastrtps_cpp'
    assert sourced('source scripts/env.sh', AVAR_DDS='loopback', **USER) == shown


@pytest.mark.parametrize('range_value', ['SUBNET', 'LOCALHOST', 'OFF', ''],
                         ids=['subnet', 'localhost', 'off', 'empty'])
def test_network_leaves_the_range_and_peers_as_the_user_set_them(range_value):
    shown = sourced('source scripts/env.sh', AVAR_DDS='network',
                    ROS_AUTOMATIC_DISCOVERY_RANGE=range_value,
                    ROS_STATIC_PEERS=USER['ROS_STATIC_PEERS'])
    assert shown['FASTRTPS_DEFAULT_PROFILES_FILE'] == shown['FASTDDS_DEFAULT_PROFILES_FILE'] \
        == UNSET
    assert shown['ROS_AUTOMATIC_DISCOVERY_RANGE'] == range_value
    assert shown['ROS_STATIC_PEERS'] == USER['ROS_STATIC_PEERS']


def test_network_keeps_the_users_own_profile_and_rmw():
    own = '/etc/fastdds/robot.xml'
    shown = sourced('source scripts/env.sh', AVAR_DDS='network', RMW_IMPLEMENTATION='rmw_x',
                    FASTRTPS_DEFAULT_PROFILES_FILE=own)
    assert shown['FASTRTPS_DEFAULT_PROFILES_FILE'] == own
    assert shown['FASTDDS_DEFAULT_PROFILES_FILE'] == UNSET
    assert shown['ROS_AUTOMATIC_DISCOVERY_RANGE'] == UNSET
    assert shown['RMW_IMPLEMENTATION'] == 'rmw_x'


def test_network_after_loopback_in_one_shell_drops_the_loopback_profile():
    shown = sourced('source scripts/env.sh; export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET; '
                    'AVAR_DDS=network source scripts/env.sh')
    assert shown['FASTRTPS_DEFAULT_PROFILES_FILE'] == shown['FASTDDS_DEFAULT_PROFILES_FILE'] \
        == UNSET
    assert shown['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'SUBNET'


def test_an_unknown_value_is_refused_with_the_allowed_ones():
    result = subprocess.run(['bash', '-c', 'source scripts/env.sh && echo sourced'], cwd=ROOT,
                            env=dict(os.environ, AVAR_DDS='wifi'), capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2 and 'sourced' not in result.stdout
    assert "AVAR_DDS must be 'loopback' (default) or 'network', got 'wifi'" in result.stderr
