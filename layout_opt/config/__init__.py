"""Configuration files: layout and problem YAML, validated with file:key-path errors."""
