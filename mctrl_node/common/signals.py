"""The signals that end the ROS 2 node, blocked in every thread so that only its main
thread's ``sigwait`` takes them (``ros2/startup.py``).

A thread that does not block a signal may be the one the kernel hands it to, and then
dies of it, and the whole node with it, before the stop frame. A thread inherits the
mask of the thread that starts it, and some start as modules are imported (numpy, which
rclpy and the messages import, starts its BLAS pool), so the script blocks the signals
before it imports the node (``entry.run``), and the node's ``main`` blocks them
again for a caller that imports it itself.
"""
import signal

#: Ctrl-C, a kill, the terminal closing; SIGUSR1 is the node's own "stop".
EXIT_SIGNALS = frozenset({signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGUSR1})


def block() -> None:
    """Block the exit signals in this thread and in every thread it starts from now on."""
    signal.pthread_sigmask(signal.SIG_BLOCK, EXIT_SIGNALS)
