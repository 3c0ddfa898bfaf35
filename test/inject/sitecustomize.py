"""A fault injected into a node the test runs as a program of its own (rosrun, ros2 run):
on ``PYTHONPATH`` (``faults.injected_env``), this module is imported by ``site`` before
the program, and patches one method when its module is first imported.

``MCTRL_INJECT=module:Class.method:trigger``: while the file ``trigger`` exists, each call
of the method raises ``InjectedFault`` instead of running; a trigger file that holds
``once`` is removed by the first call it fails (one fault), any other keeps failing
every call (a lasting fault). The test makes the file when the node is driving.
"""
import importlib.abc
import importlib.util
import os
import sys

SPEC = os.environ.get("MCTRL_INJECT", "")


class InjectedFault(RuntimeError):
    """What the patched method raises: a fault of the program's own, as a bug would."""


def failing(method, trigger):
    """``method``, failing while ``trigger`` exists."""
    def patched(*args, **kwargs):
        try:
            with open(trigger) as f:
                once = f.read().strip() == "once"
        except FileNotFoundError:
            return method(*args, **kwargs)
        if once:
            try:
                os.remove(trigger)
            except FileNotFoundError:   # another thread took this one
                return method(*args, **kwargs)
        raise InjectedFault("injected into {}".format(method.__qualname__))
    return patched


class Patcher(importlib.abc.MetaPathFinder):
    """Finds ``module`` as the others would, and patches it once it has run."""

    def __init__(self, module, owner, name, trigger):
        self.module, self.owner, self.name, self.trigger = module, owner, name, trigger

    def find_spec(self, fullname, path=None, target=None):
        if fullname != self.module:
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(fullname)
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            cls = getattr(module, self.owner)
            setattr(cls, self.name, failing(getattr(cls, self.name), self.trigger))
        spec.loader.exec_module = exec_module
        return spec


if SPEC:
    _module, _attr, _trigger = SPEC.split(":", 2)
    _owner, _name = _attr.split(".")
    sys.meta_path.insert(0, Patcher(_module, _owner, _name, _trigger))
