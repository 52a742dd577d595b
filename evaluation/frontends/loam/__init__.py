"""LeGO-LOAM-style LiDAR odometry in stages (seed sections 3.3-3.4), one module each.

``projection`` (scan -> 16 x 1800 range image), ``ground`` (floor points of the lower rings),
``segmentation`` (connected clusters, small ones dropped), ``features`` (curvature: edges and
ground planar points), ``deskew`` (each point to the end of its revolution: constant motion or
IMU rotation), ``association`` (edge-to-line and plane correspondences to the previous scan),
``optimization`` (two-step Levenberg-Marquardt), ``integration`` (the running odometry pose).
The front-ends ``lidar`` and ``lidar-inertial`` (``evaluation/frontends/lidar.py``,
``lidar_inertial.py``) chain them.

Frame: every stage works in the *scan frame*: the LiDAR's origin with base_link's axes, so "up"
is base_link's z even on a tilted mount; ``integration`` converts to odom<-base_link.
"""
