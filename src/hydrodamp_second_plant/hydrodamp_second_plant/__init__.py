"""A boom of another structure than the suite's models: the machine the suite is proved on."""
