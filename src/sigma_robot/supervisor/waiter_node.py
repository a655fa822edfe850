"""waiter_node: José's supervisor on ROS (see nodes/waiter_node and docs/supervisor.md)."""
import json
import math
import os

import rospy
import yaml
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String

from sigma_robot.supervisor import waiter_fsa
from sigma_robot.supervisor.desirability import Desirability, Grid
from sigma_robot.supervisor.dock import Dock
from sigma_robot.supervisor.localize import Localize
from sigma_robot.supervisor.look import Look
from sigma_robot.supervisor.navigate import Navigate
from sigma_robot.supervisor.people import FindPeople
from sigma_robot.supervisor.speech_client import FaceClient, SpeechClient
from sigma_robot.supervisor.tray import Tray
from sigma_robot.supervisor.waiter import DEFAULTS, Waiter


def world_home_base(world):
    """(x, y, yaw [rad]) of a simulator world's home_base (worlds/NAME.yaml or a path)."""
    import rospkg
    path = world if world.endswith('.yaml') else os.path.join(
        rospkg.RosPack().get_path('sigma_robot'), 'worlds', world + '.yaml')
    with open(path) as f:
        w = yaml.safe_load(f)
    if 'home_base' not in w:
        raise RuntimeError('%s has no home_base' % path)
    x, y, yaw = w['home_base']
    return (float(x), float(y), math.radians(float(yaw)))


def write_json(path, obj):
    """Atomically (temp file, then rename)."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        json.dump(obj, f, indent=1)
    os.replace(tmp, path)


def main():
    rospy.init_node('waiter')
    base = rospy.get_param('~base', None)
    if base is not None:
        base = (float(base[0]), float(base[1]), math.radians(float(base[2])))
    else:
        base = world_home_base(rospy.get_param('~world', 'reception'))
    home = os.environ.get('ROS_HOME', os.path.expanduser('~/.ros'))
    state_file = rospy.get_param('~state_file', os.path.join(home, 'waiter_state.json'))
    timeline_file = rospy.get_param('~timeline_file', '')
    params = {k: rospy.get_param('~' + k, v) for k, v in DEFAULTS.items()}

    nav = Navigate(frame=rospy.get_param('~frame', 'map'))
    stack_timeout = rospy.get_param('~stack_timeout', 30.0)
    if not nav.available(stack_timeout):
        rospy.logfatal('waiter: no move_base action server on %s after %.0f s (start the '
                       'navigator)', rospy.resolve_name('move_base'), stack_timeout)
        raise SystemExit(1)
    rospy.loginfo('waiter: waiting for the static map on %s', rospy.resolve_name('map'))
    try:
        grid_msg = rospy.wait_for_message('map', OccupancyGrid, timeout=stack_timeout)
    except rospy.ROSException:
        rospy.logfatal('waiter: no map on %s after %.0f s', rospy.resolve_name('map'),
                       stack_timeout)
        raise SystemExit(1)
    planner = Desirability(Grid.from_msg(grid_msg),
                           **{k: rospy.get_param('~' + k, v) for k, v in dict(
                               w_o=3.0, w_h=1.0, w_c=0.2, m=0.75, h=0.9, tau_max=10,
                               clearance=1.0, min_clearance=0.35, people_sigma=0.5).items()})
    loc = Localize(converged_xy=rospy.get_param('~localize_xy', 0.25),
                   converged_yaw=rospy.get_param('~localize_yaw', 0.15),
                   spin_speed=rospy.get_param('~localize_spin', 0.0))
    look = Look()
    global_loc = True
    try:
        rospy.wait_for_service(loc.service, timeout=rospy.get_param('~localizer_timeout', 10.0))
    except rospy.ROSException:
        global_loc = False
        rospy.logwarn('waiter: no %s service (sigma-MCL): docking without global localization',
                      rospy.resolve_name(loc.service))
    dock = Dock(nav, loc, look, base=base, global_localize=global_loc,
                approach_distance=rospy.get_param('~approach_distance', 2.0),
                tolerance_m=rospy.get_param('~dock_tolerance_m', 0.10),
                tolerance_deg=rospy.get_param('~dock_tolerance_deg', 5.0))
    pub_answer = rospy.Publisher('screen/answer', String, queue_size=10)

    def answered(a):
        pub_answer.publish(String(json.dumps(a)))
    if rospy.get_param('~screen', True):
        from sigma_robot.supervisor.screen import Screen
        screen = Screen(port=rospy.get_param('~port', 8080), on_answer=answered,
                        fsa=waiter_fsa.fsa_graph()).start()
        rospy.loginfo('waiter: the robot screen is at %s', screen.url)
        url_pub = rospy.Publisher('screen/url', String, queue_size=1, latch=True)
        url_pub.publish(String(screen.url))
    else:                       # answers only through screen/press
        from sigma_robot.supervisor.fakes import FakeScreen
        screen = FakeScreen()
    rospy.Subscriber('screen/press', String, lambda m: screen.press(m.data), queue_size=10)
    pub_state = rospy.Publisher('waiter/state', String, queue_size=2, latch=True)
    pub_event = rospy.Publisher('waiter/event', String, queue_size=50)

    resume = None
    if rospy.get_param('~resume', True) and os.path.exists(state_file):
        with open(state_file) as f:
            resume = json.load(f)
        rospy.loginfo('waiter: resuming from %s (state %s)', state_file, resume.get('state'))

    speech = SpeechClient()
    people = FindPeople(persons_topic=rospy.get_param('~persons_topic', ''))
    w = Waiter(nav, dock, Tray(), people, speech, FaceClient(), planner, loc.pose,
               look=look, screen=screen, params=params, resume=resume,
               log=lambda e: pub_event.publish(String(json.dumps(e))))
    last_state = [None]
    last_save = [rospy.Time.now().to_sec()]
    t_start = last_save[0]

    def save():
        write_json(state_file, w.snapshot())
        if timeline_file:
            write_json(timeline_file, {'timeline': w.timeline, 'base': base})

    rospy.on_shutdown(lambda: (save(), screen.stop() if hasattr(screen, 'stop') else None))
    rate = rospy.Rate(rospy.get_param('~rate', 5.0))
    while not rospy.is_shutdown():
        w.tick(rospy.Time.now().to_sec())
        speech.pump()
        if w.state != last_state[0]:
            last_state[0] = w.state
            pub_state.publish(String(w.state))
            save()
        if people._stamp is None and rospy.Time.now().to_sec() - t_start > 30.0:
            rospy.logwarn_once('waiter: nothing on %s for 30 s (the perception): wandering '
                               'until people are seen', rospy.resolve_name('people'))
        if not w.tray.known() and rospy.Time.now().to_sec() - t_start > 30.0:
            rospy.logwarn_once('waiter: nothing on %s / %s for 30 s (the tray monitor): waiting'
                               ' at the start', rospy.resolve_name('tray/level'),
                               rospy.resolve_name('tray/event'))
        if rospy.Time.now().to_sec() - last_save[0] > 10.0:      # the timeline now and then
            last_save[0] = rospy.Time.now().to_sec()
            save()
        screen.update(talking=speech.busy(),       # the last utterance stays readable
                      info={'tray_level': None if w.tray.level is None else round(w.tray.level, 2),
                            'goal': None if w.goal is None else [round(v, 2) for v in w.goal],
                            'groups_served': len(w.served), 'trips': w.trips})
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
