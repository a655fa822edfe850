"""HOMER's simulated battery (issue 15 item 3), ROS-free: a level in [0, 1] that drains by a
fixed share per second of running and per metre driven (ground truth). nodes/battery_sim
publishes it on `battery/level` (std_msgs/Float32) each second; the MS-MDP's Manager marks
`battery_low` below 0.2 (messenger_observations.MsmdpState; until it is back above 0.5) and
its Navigator then goes home, where the battery charges (1/120 per second while within 0.5 m of
home and standing).

Defaults: 1/7200 per second (two hours standing) and 1/1000 per metre (a kilometre of
driving); a delivery in the office (≈ 300 s, ≈ 30 m) uses ≈ 7 %."""
import math

DRAIN_PER_S = 1.0 / 7200
DRAIN_PER_M = 1.0 / 1000
CHARGE_PER_S = 1.0 / 120        # at home (the charger): full in two minutes


class Battery(object):
    def __init__(self, level=1.0, drain_per_s=DRAIN_PER_S, drain_per_m=DRAIN_PER_M,
                 charge_per_s=CHARGE_PER_S):
        if not 0.0 <= level <= 1.0:
            raise ValueError('battery: initial level %r is not in [0, 1]' % (level,))
        if drain_per_s < 0 or drain_per_m < 0:
            raise ValueError('battery: drains must be >= 0 (got %r /s, %r /m)'
                             % (drain_per_s, drain_per_m))
        self.level, self.drain_per_s, self.drain_per_m = float(level), drain_per_s, drain_per_m
        self.charge_per_s = charge_per_s
        self._t = self._xy = None
        self.distance = 0.0

    def update(self, t, xy=None, charging=False):
        """Advances to time t [s] with the robot at xy (m) or None (charging: standing at
        the charger, the level rises by charge_per_s instead); returns the level."""
        if self._t is not None and t > self._t:
            dt = t - self._t
            self.level += self.charge_per_s * dt if charging else -self.drain_per_s * dt
        if xy is not None:
            if self._xy is not None:
                d = math.hypot(xy[0] - self._xy[0], xy[1] - self._xy[1])
                self.distance += d
                self.level -= self.drain_per_m * d
            self._xy = tuple(xy[:2])
        self._t = t if self._t is None else max(self._t, t)
        self.level = min(1.0, max(0.0, self.level))
        return self.level
