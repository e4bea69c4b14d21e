"""What every hydrodamp package shares: the machine description (schema, units, loading), the physics
laws that both the simulator and the estimator evaluate, operator profiles, named errors, CLI
conventions and the nodes' ROS runtime. It imports no other hydrodamp package."""
