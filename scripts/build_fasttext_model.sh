#!/usr/bin/env bash
# Builds the offline fastText model at $AVAR_FASTTEXT_MODEL from Debian's dict-gcide and wordnet-base
# text (avar_ros.core.audio.fasttext_model); a cached model whose inputs are unchanged is kept (seconds).
# Called by scripts/setup.sh with scripts/env.sh sourced.
set -euo pipefail
if [ ! -f /usr/share/dictd/gcide.dict.dz ] || [ ! -f /usr/share/wordnet/data.verb ]; then
  echo "[setup] installing the corpus packages dict-gcide and wordnet-base"
  apt-get update -qq && apt-get install -y -qq dict-gcide wordnet-base > /dev/null
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root" && python -m avar_ros.cli.main build-fasttext --output "$AVAR_FASTTEXT_MODEL"
