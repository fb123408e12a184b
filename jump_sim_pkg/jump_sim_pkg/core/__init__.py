"""The physics of a jump, pure MuJoCo and numpy: nothing here imports rclpy or a message
package (tests/test_architecture.py reads the imports)."""
