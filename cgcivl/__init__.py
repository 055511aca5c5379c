"""cgcivl: a reproducible replication of Conservative Offline Goal-Conditioned Implicit V-Learning.

Data flows one way: data -> sampling -> agents -> train -> evaluate -> results -> report.
"""
__version__ = "0.1.0"
