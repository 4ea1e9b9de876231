"""Skeleton layouts (BODY_25) and joint-table lookups."""
