"""Typed study configuration: YAML → validated pydantic models (unknown keys forbidden)."""
