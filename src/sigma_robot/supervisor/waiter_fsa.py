"""José's supervisor FSA (thesis Fig 2.8, DIGEST §2.7): the one place that defines the graph.
The engine is python3-transitions; the page and docs draw the same table (fsa_graph(), to_dot()).

The first seven rows are the figure's edges (which states they join is reconstructed from the
text, as in the digest); the last two are ours, for the thesis' lesson that people move:
re-planning while driving to a target (it moved, or the navigator gave up on the goal) and
retrying a failed docking, so the supervisor never stops silently."""
STATES = ['start', 'to_serve_location', 'serving', 'go_to_base', 'done']

# (trigger, source, dest, condition as labelled in the figure, supervisor action)
TABLE = [
    ('has_food_and_target', 'start', 'to_serve_location',
     'Has-food-in-tray & Has-target-location', 'navigator -> desirability goal'),
    ('at_target', 'to_serve_location', 'serving', 'At-target-location',
     'speech + face offer food ("Would you like an appetizer?")'),
    ('has_food_and_target', 'serving', 'to_serve_location',
     'Has-food-in-tray & Has-target-location', 'after the pause: re-run the goal planner'),
    ('no_food', 'serving', 'go_to_base', 'No-food-in-tray',
     '"I have no food left!"; dock: ~2 m from base, global localization, precise approach'),
    ('no_food', 'to_serve_location', 'go_to_base', 'No-food-in-tray', 'same as above'),
    ('reached_base', 'go_to_base', 'start', 'Reached-base', 'wait for a refill'),
    ('no_more_food', 'start', 'done', 'No-more-food', 'stop'),
    # ours
    ('replan', 'to_serve_location', 'to_serve_location', 'Target-moved | Goal-failed',
     'cancel the goal, re-run the goal planner (a failed target counts as visited for retry_after s, then is retried from another serving pose)'),
    ('dock_failed', 'go_to_base', 'go_to_base', 'Dock-failed', 'say so, retry the docking'),
]

UTTERANCES = {
    'offer': 'Would you like an appetizer?',
    'help_yourself': 'Please, help yourself!',
    'declined': 'Maybe later. Enjoy the party!',
    'enjoy': 'Enjoy!',
    'no_food': 'I have no food left!',
    'stealing': 'Stop stealing food!',
    'sorry': "I'm sorry, excuse me.",
    'lost': 'I am a bit lost. Let me try again.',
    'refill': 'Please refill my tray.',
    'done': 'Thank you, that was fun. Good night!',
}


def transitions_list():
    """TABLE in python3-transitions' format."""
    return [dict(trigger=t, source=s, dest=d) for t, s, d, _, _ in TABLE]


def fsa_graph():
    """{'states': [...], 'edges': [[from, to, condition], ...]} for the web page."""
    return {'states': list(STATES), 'edges': [[s, d, c] for _, s, d, c, _ in TABLE]}


def to_dot():
    """The graph in Graphviz DOT (docs: `dot -Tpng`)."""
    lines = ['digraph waiter {', '  rankdir=LR; node [shape=box, style=rounded];']
    lines += ['  %s;' % s for s in STATES]
    lines += ['  %s -> %s [label="%s"];' % (s, d, c) for _, s, d, c, _ in TABLE]
    return '\n'.join(lines + ['}']) + '\n'


def markdown_table():
    rows = ['| from | condition | to | supervisor action |', '|---|---|---|---|']
    rows += ['| %s | %s | %s | %s |' % (s, c, d, a) for _, s, d, c, a in TABLE]
    return '\n'.join(rows) + '\n'
