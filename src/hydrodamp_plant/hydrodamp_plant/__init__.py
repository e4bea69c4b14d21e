"""Nonlinear lumped-parameter simulator of valve-controlled hydraulic machines (crane) publishing what the real sensors would."""
