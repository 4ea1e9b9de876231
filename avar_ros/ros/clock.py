"""Clock-jump callbacks: sim time restarted (a looped bag) or skipped, the system clock set."""
from rclpy.clock import JumpThreshold
from rclpy.duration import Duration

# A jump forward of more than 1 s or any step back of more than 1 ms.
JUMP_THRESHOLD = JumpThreshold(min_forward=Duration(seconds=1.0),
                               min_backward=Duration(seconds=-0.001))


def watch_clock_jumps(node, callback):
    """Call `callback(jump)` through the node's callback guard when its clock jumps.

    Returns the handle; the node must keep it, or the callback is unregistered.
    """
    return node.get_clock().create_jump_callback(
        JUMP_THRESHOLD, post_callback=node.guard.wrap(callback))
