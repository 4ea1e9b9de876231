#!/usr/bin/env bash
# The main job: sets up what is missing (scripts/setup.sh), then replays the bundled SYNTHETIC demo
# session through sensor_sim, pose_refiner, vision_classifier, audio_classifier and fusion, each its own
# process over Fast DDS, printing every /avar/activity and a summary. Extra arguments go to `avar demo`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( 1 + $$ % 100 ))}"
exec avar demo "$@"
