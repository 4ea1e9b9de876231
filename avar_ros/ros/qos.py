"""QoS profiles: sensor-data for skeleton streams, reliable for results."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Sensor data: best effort, keep last 10 (rclpy's qos_profile_sensor_data keeps 5); 10 frames =
# 1/3 s at 30 fps ride out a process being descheduled on a loaded 2-core machine.
SENSOR = QoSProfile(
    reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE,
    history=HistoryPolicy.KEEP_LAST, depth=10)

RESULTS = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
    history=HistoryPolicy.KEEP_LAST, depth=50)

# Latched state (the class set on /avar/activities): late joiners get the last message.
LATCHED = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
    history=HistoryPolicy.KEEP_LAST, depth=1)
