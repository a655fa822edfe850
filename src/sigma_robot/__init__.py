"""sigma_robot Python package: supervisor, POMDP binding and tools."""
