"""The hydrodamp topic contract from a real machine's CAN bus (python-can, DBC)."""
