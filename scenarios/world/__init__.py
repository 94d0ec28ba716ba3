"""The soccer world: field and robot bodies (pybullet), analytic cameras, rendering and world variants."""
