"""Suite-level tools: recorder, player, bag recovery, the launcher, reports from bags, the demo."""
