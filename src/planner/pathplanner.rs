//! PathPlanner paths (`.path`, version 2025.0): the geometry, the heading and the constraints.
