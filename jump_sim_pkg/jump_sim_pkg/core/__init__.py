"""The physics of a jump and what is made of it (MuJoCo, numpy; Dask for sweeps, matplotlib
for renders): nothing here imports rclpy or a message package (tests/test_architecture.py
reads the imports)."""
