"""Tray-level behaviour: the tray monitor's food level (std_msgs/Float32 `tray/level`, 0-1,
the minimum over a 10 s history, §2.6) and events (std_msgs/String `tray/event`:
`has_food` | `no_food`). The ROS-free TrayState does the bookkeeping (tested alone)."""


class TrayState(object):
    """has_food(): the last event says so, or (before any event) the level is above
    empty_level. taken(): how many times the level dropped by more than take_drop since the
    last call (someone took food)."""

    def __init__(self, empty_level=0.05, take_drop=0.02):
        self.empty_level, self.take_drop = empty_level, take_drop
        self.level = None
        self.event = None
        self._ref = None
        self._taken = 0
        self.events = []

    def on_level(self, level):
        level = float(level)
        if not 0.0 <= level <= 1.0:
            raise ValueError('tray/level %.3f outside [0, 1]' % level)
        if self._ref is None or level > self._ref:
            self._ref = level            # refilled (the monitor only raises it on persistence)
        elif self._ref - level > self.take_drop:
            self._taken += 1
            self._ref = level
        self.level = level

    def on_event(self, event):
        if event not in ('has_food', 'no_food'):
            raise ValueError("tray/event %r is neither 'has_food' nor 'no_food'" % event)
        self.event = event
        self.events.append(event)

    def has_food(self):
        if self.event is not None:
            return self.event == 'has_food' and (self.level is None or self.level > 0.0)
        return self.level is not None and self.level > self.empty_level

    def known(self):
        return self.level is not None or self.event is not None

    def taken(self):
        n, self._taken = self._taken, 0
        return n


class Tray(TrayState):
    """TrayState fed by the tray monitor's topics."""

    def __init__(self, level_topic='tray/level', event_topic='tray/event', **kw):
        import rospy
        from std_msgs.msg import Float32, String
        TrayState.__init__(self, **kw)
        self._sub = [rospy.Subscriber(level_topic, Float32, self._level, queue_size=5),
                     rospy.Subscriber(event_topic, String, self._event, queue_size=5)]

    def _level(self, msg):
        import rospy
        try:
            self.on_level(msg.data)
        except ValueError as e:
            rospy.logwarn_throttle(10, 'tray: %s' % e)

    def _event(self, msg):
        import rospy
        try:
            self.on_event(msg.data)
        except ValueError as e:
            rospy.logwarn_throttle(10, 'tray: %s' % e)
