#!/usr/bin/env bash
# demo_messenger.sh - the `make demo` task (devel space sourced, cwd = the repository root):
# HOMER the messenger delivers one message in the office on the real simulator stack under the
# POMDP (docs/messenger.md): the simulator with the sender and the receiver, the map loader,
# ground-truth localization, the navigator (move_base), the face detector, the 1-Hz observation
# node, the robot's page with the simulated people's answers, speech, the executive node.
# Prints the Fig 4.6/4.7-style timeline (time, what was observed, the new action), the result
# JSON line and where the outputs are. DEMO_SEED (6: alice -> bob at his first location).
set -euo pipefail
BIN=$(catkin_find --first-only --libexec sigma_robot)
OUT=out/demo_messenger
SEED=${DEMO_SEED:-6}
rm -rf "$OUT"
mkdir -p "$OUT"
echo "demo: HOMER the messenger, POMDP, office, seed $SEED (real simulator stack; the first run"
echo "      solves the POMDP once, ~10-40 s, cached in \$ROS_HOME/messenger) ..."
set +e
"$BIN"/run_task messenger --policy pomdp --world office --seed "$SEED" --out "$OUT" \
  --trace --bag --time-limit 600 --wall-limit 1500 > "$OUT/result.json"
code=$?
set -e
echo "demo: the result (delivered to the right person, contacts, simulated time, questions):"
cat "$OUT/result.json"
/usr/bin/python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
d = json.load(open(os.path.join(out, 'timeline.json')))
print('demo: what HOMER said:')
for t, text in d['said']:
    print('  %4d s  %s' % (t, text))
print('demo: outputs in %s/:' % out)
for f, what in [('timeline.json', 'per second: action, observation; events; ground-truth route'),
                ('trace.txt', 'the Fig 4.6/4.7-style lines above'),
                ('run.png', 'the route over the occupancy map, the people, home'),
                ('run.bag', 'poses, faces, page answers, observations, actions, navigation'),
                ('speech/', 'one WAV + text per utterance'),
                ('world.yaml', "the run's world (office + the people)"),
                ('run.launch', 'what was launched'), ('roslaunch.log', 'the nodes\' output')]:
    if os.path.exists(os.path.join(out, f)):
        print('  %-14s %s' % (f, what))
PY
exit $code
