"""cgcivl: a reproducible replication of Conservative Offline Goal-Conditioned Implicit V-Learning.

Data flows one way: data -> sampling -> agents -> train -> evaluate -> results -> report.
"""
import os

# Nothing here renders: MuJoCo runs without an OpenGL context, so no display (or EGL) is needed. A user who
# sets MUJOCO_GL keeps theirs.
os.environ.setdefault("MUJOCO_GL", "disabled")

__version__ = "0.1.0"
