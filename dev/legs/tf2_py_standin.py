"""A stand-in for ROS's compiled tf2_py, for the Python 3.8 leg only.

Debian's tf2_py is built for the system's Python; tf2_ros imports it at import time,
though broadcasting a transform (all the node does with TF) never calls it. This gives
tf2_ros the names it imports; any lookup says plainly that it is not there.
"""


class TransformException(Exception):
    pass


class ConnectivityException(TransformException):
    pass


class LookupException(TransformException):
    pass


class ExtrapolationException(TransformException):
    pass


class InvalidArgumentException(TransformException):
    pass


class TimeoutException(TransformException):
    pass


class BufferCore:
    """No transforms are kept: the stand-in only lets tf2_ros import."""

    def __init__(self, cache_time=None):
        self.cache_time = cache_time

    def __getattr__(self, name):
        raise TransformException("tf2_py stand-in of the Python 3.8 leg: no {}".format(name))
