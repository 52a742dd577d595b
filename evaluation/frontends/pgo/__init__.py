"""slamgym-pgo's parts, one concept per module: ``keyframes`` (when, and their deskewed
submaps), ``scan_context`` (place descriptor, ring-key retrieval, yaw), ``verification`` (ICP and
the acceptance tests), ``graph`` (the GTSAM iSAM2 pose graph). The front-end that wires them is
:mod:`slamgym.evaluation.frontends.slamgym_pgo`."""
