"""Float64 NumPy/SciPy reference implementations that the Warp kernels are tested against.

Written independently of handover.kernels (no shared code), quaternions in (x, y, z, w) order.
"""
