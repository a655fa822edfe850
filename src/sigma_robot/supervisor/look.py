"""Look behaviour: the head tilt (std_msgs/Float64 `head/tilt` [rad], positive looks down,
REP 103; the simulator's tilt joint takes it and reports `head/tilt_state`). A robot without a
tilt head simply has nobody subscribed; the behaviour then does nothing harmful."""

# Tilts per activity [rad]: the floor ahead while driving (obstacle view), faces at
# conversation distance, the walls' landmarks while localizing.
PRESETS = {'drive': 0.35, 'people': -0.10, 'localize': 0.0}


class Look(object):
    def __init__(self, topic='head/tilt', state_topic='head/tilt_state', presets=None):
        import rospy
        from std_msgs.msg import Float64
        self.presets = dict(PRESETS, **(presets or {}))
        self._pub = rospy.Publisher(topic, Float64, queue_size=1, latch=True)
        self._state = None
        self.current = None
        rospy.Subscriber(state_topic, Float64, self._on_state, queue_size=1)

    def _on_state(self, msg):
        self._state = msg.data

    def set(self, tilt):
        from std_msgs.msg import Float64
        self.current = float(tilt)
        self._pub.publish(Float64(self.current))

    def mode(self, name):
        """Tilts to a preset ('drive', 'people', 'localize'); unknown names raise KeyError."""
        if name not in self.presets:
            raise KeyError('look: unknown mode %r (known: %s)' % (name, ', '.join(sorted(self.presets))))
        self.set(self.presets[name])
        self.current_mode = name

    def state(self):
        """The joint's reported tilt [rad], or None when nothing reports it."""
        return self._state
