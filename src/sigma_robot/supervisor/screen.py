"""The robot's screen as a web page (the HOMER GUI of thesis Ch. 4, for a tablet or the laptop on
the robot), served by the supervisor with tornado: the face, the current utterance, the robot's
state and its FSA, and buttons/forms for people's answers (yes/no, a name, a message).

ROS-free: the supervisor calls update()/ask(); a browser's answers arrive in answers()
(thread-safe queue) and through the optional on_answer callback.

  GET /            the page (web/index.html)
  GET /face.png    ?e=EXPRESSION&m=MOUTH  the face drawing (face.render)
  GET /state       the state as JSON (for scripts)
  WS  /ws          server -> page: {"type": "state", ...}; page -> server:
                   {"type": "answer", "id": QUESTION_ID, "kind": "yes_no"|"name"|"message",
                    "value": "..."}
"""
import asyncio
import json
import os
import queue
import threading
import time

import cv2
import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web
import tornado.websocket

from sigma_robot.supervisor import face

WEB_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'web')
ANSWER_KINDS = ('yes_no', 'name', 'message')


class _Index(tornado.web.RequestHandler):
    def get(self):
        self.set_header('Content-Type', 'text/html; charset=utf-8')
        self.set_header('Cache-Control', 'no-store')
        with open(os.path.join(WEB_DIR, 'index.html'), 'rb') as f:
            self.write(f.read())


class _Face(tornado.web.RequestHandler):
    cache = {}

    def get(self):
        e = self.get_argument('e', 'neutral')
        try:
            m = round(min(1.0, max(0.0, float(self.get_argument('m', '0')))), 1)
        except ValueError:
            raise tornado.web.HTTPError(400, 'face.png: m must be a number in [0, 1]')
        if e not in face.EXPRESSIONS:
            raise tornado.web.HTTPError(400, 'face.png: unknown expression %r' % e)
        key = (e, m)
        if key not in self.cache:
            img = face.render(e, m)
            self.cache[key] = cv2.imencode('.png', cv2.cvtColor(img, cv2.COLOR_RGB2BGR))[1].tobytes()
        self.set_header('Content-Type', 'image/png')
        self.set_header('Cache-Control', 'max-age=3600')
        self.write(self.cache[key])


class _State(tornado.web.RequestHandler):
    def initialize(self, screen):
        self.screen = screen

    def get(self):
        self.set_header('Content-Type', 'application/json')
        self.write(json.dumps(self.screen.snapshot()))


class _Socket(tornado.websocket.WebSocketHandler):
    def initialize(self, screen):
        self.screen = screen

    def open(self):
        self.screen._clients.add(self)
        self.write_message(json.dumps(dict(self.screen.snapshot(), type='state')))

    def on_close(self):
        self.screen._clients.discard(self)

    def on_message(self, message):
        self.screen._on_message(message)


class Screen(object):
    def __init__(self, port=8080, address='', on_answer=None, fsa=None):
        """port 0 picks a free port (self.port tells which); fsa: {'states': [...],
        'edges': [[from, to, label], ...]} drawn on the page."""
        self.on_answer = on_answer
        self._lock = threading.Lock()
        self._state = {'robot_state': '', 'utterance': '', 'expression': 'neutral',
                       'talking': False, 'question': None, 'fsa': fsa, 'info': {}, 'seq': 0}
        self._answers = queue.Queue()
        self._clients = set()
        self._sockets = tornado.netutil.bind_sockets(port, address or None)
        self.port = self._sockets[0].getsockname()[1]
        self._loop = None
        self._thread = None
        self.errors = []

    @property
    def url(self):
        return 'http://localhost:%d/' % self.port

    def start(self):
        ready = threading.Event()

        def run():
            asyncio.set_event_loop(asyncio.new_event_loop())
            app = tornado.web.Application([
                (r'/', _Index), (r'/face.png', _Face), (r'/state', _State, dict(screen=self)),
                (r'/ws', _Socket, dict(screen=self))])
            server = tornado.httpserver.HTTPServer(app)
            server.add_sockets(self._sockets)
            self._loop = tornado.ioloop.IOLoop.current()
            ready.set()
            self._loop.start()
            server.stop()
        self._thread = threading.Thread(target=run, name='screen', daemon=True)
        self._thread.start()
        ready.wait(10)
        return self

    def stop(self):
        if self._loop is not None:
            self._loop.add_callback(self._loop.stop)
            self._thread.join(5)
            self._loop = None

    def snapshot(self):
        with self._lock:
            return json.loads(json.dumps(self._state))

    def update(self, **fields):
        """Changes fields of the shown state (robot_state, utterance, expression, talking, info,
        fsa) and pushes the state to every open page."""
        with self._lock:
            self._state.update(fields)
            self._state['seq'] += 1
        self._push()

    def ask(self, qid, text, kind='yes_no'):
        """Shows a question; the answer comes back with the same id."""
        if kind not in ANSWER_KINDS:
            raise ValueError('screen: question kind %r is not one of %s' % (kind, ANSWER_KINDS))
        self.update(question={'id': str(qid), 'text': text, 'kind': kind})

    def clear_question(self):
        self.update(question=None)

    def answers(self):
        """Answers received since the last call: list of {'id', 'kind', 'value', 'time'}."""
        out = []
        while True:
            try:
                out.append(self._answers.get_nowait())
            except queue.Empty:
                return out

    def press(self, answer):
        """Injects an answer as a page would send it (dict or JSON text)."""
        self._on_message(answer if isinstance(answer, str) else json.dumps(answer))

    def _on_message(self, message):
        try:
            m = json.loads(message)
            if m.get('type', 'answer') != 'answer':
                raise ValueError('unknown message type %r' % m.get('type'))
            kind, value = m.get('kind'), str(m.get('value', '')).strip()
            if kind not in ANSWER_KINDS:
                raise ValueError('answer kind %r is not one of %s' % (kind, ANSWER_KINDS))
            if kind == 'yes_no' and value not in ('yes', 'no'):
                raise ValueError("a yes_no answer must be 'yes' or 'no', not %r" % value)
            a = {'id': str(m.get('id', '')), 'kind': kind, 'value': value, 'time': time.time()}
        except (ValueError, AttributeError) as e:
            self.errors.append('screen: bad message from the page %r: %s' % (message[:200], e))
            return
        self._answers.put(a)
        if self.on_answer is not None:
            self.on_answer(a)

    def _push(self):
        loop = self._loop
        if loop is None:
            return
        text = json.dumps(dict(self.snapshot(), type='state'))

        def send():
            for c in list(self._clients):
                try:
                    c.write_message(text)
                except tornado.websocket.WebSocketClosedError:
                    self._clients.discard(c)
        loop.add_callback(send)
