"""Suite-level tools: the MCAP recorder (and, with later issues, the player and the launcher)."""
