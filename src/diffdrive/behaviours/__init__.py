"""Obstacle-avoidance behaviours.

Go-to-goal, avoid, switching, blending, boundary following, VFH and bug2.
"""
