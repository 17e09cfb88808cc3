//! Choreo trajectories (`.traj`, schema version 3): read and written.
