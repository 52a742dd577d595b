"""The parts of the ``vineslam`` front-end, one concept per module.

* :mod:`.particles`: the particle set (poses of base_link in the map frame and weights).
* :mod:`.motion`: propagation by the odometry prior's relative motion plus motion noise.
* :mod:`.features`: corner / planar point features of a scan (curvature along each ring).
* :mod:`.voxel_map`: the voxel-grid map of point features as a truncated distance lookup.
* :mod:`.semiplanes`: RANSAC planes with convex-hull boundaries, their map and merging.
* :mod:`.likelihood`: per-particle log-likelihood of a scan's features and semiplanes.
* :mod:`.resampling`: effective sample size and low-variance (systematic) resampling.
* :mod:`.arrays`: numpy idioms for the hot paths, bit-equal to the plain ones but faster.
"""
