"""Dock behaviour: José's docking procedure (thesis §2.3.1/§2.5). Drive to a point
`approach_distance` (2 m) in front of the base, turn to face it, localize globally, then make the
final approach to the base pose with a move_base goal (the navigator's goal tolerance is its
precise mode). Without a global localizer (global_localize=False, e.g. the simulator's
ground-truth localization) the localize stage is skipped. ROS-free: it drives the Navigate / Localize / Look interfaces, so it is tested
with fakes.

    proc = Dock(nav, loc, look, base=(1.5, 6.0, 0.0)).procedure()
    while proc.step() is None: sleep          # proc.stage tells where it is
    proc.result -> DockResult
"""
import collections
import math

from sigma_robot.supervisor.geometry import ahead, pose_error, wrap

DockResult = collections.namedtuple('DockResult', 'success reason error_m error_deg stages')
# reason: 'docked' | 'approach_failed' | 'final_failed' | 'not_localized' | 'off_target'


class Procedure(object):
    """Runs a generator that yields stage names while it waits and returns its result:
    step() advances it once and returns None while it runs, the result when it has ended."""

    def __init__(self, gen):
        self._gen = gen
        self.stage = None
        self.result = None
        self.done = False

    def step(self):
        if self.done:
            return self.result
        try:
            self.stage = next(self._gen)
        except StopIteration as e:
            self.done, self.result = True, e.value
        return self.result


class Dock(object):
    def __init__(self, navigate, localize, look=None, base=(0.0, 0.0, 0.0),
                 approach_distance=2.0, nav_timeout=120.0, localize_timeout=30.0,
                 localize_retries=2, final_retries=1, tolerance_m=0.10, tolerance_deg=5.0,
                 global_localize=True):
        self.nav, self.loc, self.look = navigate, localize, look
        self.base = tuple(base)
        self.approach_distance = approach_distance
        self.nav_timeout, self.localize_timeout = nav_timeout, localize_timeout
        self.localize_retries, self.final_retries = localize_retries, final_retries
        self.tolerance_m, self.tolerance_deg = tolerance_m, tolerance_deg
        self.global_localize = global_localize   # False: no global localizer (trust the pose)

    def approach_pose(self):
        """The pre-docking pose: approach_distance in front of the base, facing the base."""
        x, y = ahead(self.base, self.approach_distance)
        return (x, y, wrap(self.base[2] + math.pi))

    def procedure(self):
        return Procedure(self._run())

    def _drive(self, pose, stages, name):
        stages.append(name)
        self.nav.start(pose[0], pose[1], pose[2], self.nav_timeout)
        while True:
            r = self.nav.poll()
            if r is not None:
                return r
            yield name

    def _run(self):
        stages = []
        # 1. near the base (dead reckoning / the current estimate is good enough for 2 m)
        if self.look is not None:
            self.look.mode('drive')
        r = yield from self._drive(self.approach_pose(), stages, 'approach')
        if not r.success:
            r = yield from self._drive(self.approach_pose(), stages, 'approach')
            if not r.success:
                return DockResult(False, 'approach_failed', float('nan'), float('nan'), stages)
        # 2. global localization, facing the base
        if self.look is not None:
            self.look.mode('localize')
        localized = not self.global_localize
        for _ in range(1 + self.localize_retries if self.global_localize else 0):
            stages.append('localize')
            self.loc.start(self.localize_timeout)
            while self.loc.poll() is None:
                yield 'localize'
            if self.loc.poll().success:
                localized = True
                break
        if not localized:
            return DockResult(False, 'not_localized', float('nan'), float('nan'), stages)
        # 3. final approach; retried from where it stopped while it is off target
        if self.look is not None:
            self.look.mode('drive')
        err = (float('nan'), float('nan'))
        for _ in range(1 + self.final_retries):
            r = yield from self._drive(self.base, stages, 'final')
            pose = self.loc.pose()
            if pose is not None:
                err = pose_error(pose, self.base)
            if r.success and err[0] <= self.tolerance_m and err[1] <= self.tolerance_deg:
                return DockResult(True, 'docked', err[0], err[1], stages)
        reason = 'final_failed' if not r.success else 'off_target'
        return DockResult(False, reason, err[0], err[1], stages)
