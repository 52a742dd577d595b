"""LeGO-LOAM's mapping stages (Shan and Englot, IROS 2018), one module each, on top of the
odometry stages of ``loam``: ``scan_to_map`` (6-DOF scan-to-map registration with the
degeneracy projection), ``keyframes`` (0.3 m keyframes in iSAM2), ``local_map`` (the keyframes
within 50 m, voxelised), ``loop_closure`` (ICP, LeGO-LOAM's option) and ``fusion`` (the mapped
pose composed with the odometry since, at scan rate). ``evaluation/frontends/lego_loam.py``
chains them.
"""
