"""Block H9: load mass and actuator motion from workport pressures and valve current."""
