"""The policies' speech and face behaviours: say(text, expression) queues an utterance for the
`say` action (speech_node) and returns at once; show(expression) publishes face/expression."""
import collections


class SpeechClient(object):
    """Utterances are sent one after the other (pump() sends the next when the last ended;
    the supervisor calls it every tick). Without a say server they are logged and dropped."""

    def __init__(self, ns='say', server_timeout=5.0):
        import actionlib
        import rospy
        from sigma_robot.msg import SayAction
        self._client = actionlib.SimpleActionClient(ns, SayAction)
        self.available = self._client.wait_for_server(rospy.Duration(server_timeout))
        if not self.available:
            rospy.logwarn('speech: no `%s` action server (speech_node); utterances are only '
                          'logged', rospy.resolve_name(ns))
        self._queue = collections.deque()
        self._busy = False
        self.said = []

    def say(self, text, expression='neutral'):
        self._queue.append((text, expression))
        self.pump()

    def busy(self):
        return self._busy or bool(self._queue)

    def pump(self):
        import rospy
        from actionlib_msgs.msg import GoalStatus
        from sigma_robot.msg import SayGoal
        if self._busy:
            st = self._client.get_state()
            if st in (GoalStatus.PENDING, GoalStatus.ACTIVE):
                return
            self._busy = False
        if not self._queue:
            return
        text, expression = self._queue.popleft()
        self.said.append(text)
        rospy.loginfo('say: %s', text)
        if self.available:
            self._client.send_goal(SayGoal(text=text, expression=expression))
            self._busy = True


class FaceClient(object):
    def __init__(self, topic='face/expression'):
        import rospy
        from std_msgs.msg import String
        self._pub = rospy.Publisher(topic, String, queue_size=5, latch=True)

    def show(self, expression):
        from std_msgs.msg import String
        self._pub.publish(String(expression))
