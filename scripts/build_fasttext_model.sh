#!/usr/bin/env bash
# Placeholder replaced by the audio issue: builds the offline fastText model.
exit 0
