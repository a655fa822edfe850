"""Factored MDP policies and factored-observation belief tracking for the supervisor.

FactoredPolicy reads a policy written by ``mdp solve FILE --out FILE.policy`` (the value and
policy ADDs over the state variables; format in src/pomdp/factored_policy.h) and looks up the
action for a state given as ``{var: value}``; pure Python, no compiled code::

    from sigma_robot.factored import FactoredPolicy
    pol = FactoredPolicy.load('models/messenger/navigator.policy')
    pol.action({'battery_low': 'true', 'has_message': 'no', ...})   # -> action name
    pol.value({...})                                                 # -> V(s)

FactoredBelief tracks the belief of a factored POMDP flattened by
``mdp flatten FILE --out FILE.pomdp`` (a Cassandra file whose header names the state and
observation variables), through the compiled sigma_robot.pomdp model; an observation is a
``{obs_var: value}`` dict::

    bel = FactoredBelief.load('tiger.pomdp')
    bel.update('listen', {'growl': 'growl-left'})
    bel.marginals()['tiger-location']   # {'tiger-left': 0.85, 'tiger-right': 0.15}

See docs/pomdp_factored.md.
"""


class FactoredPolicy(object):
    """A solved factored MDP: variables, actions, and the value / policy diagrams."""

    def __init__(self, variables, actions, nodes, value_root, policy_root, value_init,
                 source=''):
        self.variables = variables          # [(name, [values])]
        self.actions = actions              # [names]
        self.value_init = value_init
        self.source = source
        self._nodes = nodes                 # [(var index or -1, leaf value, [kids])]
        self._value_root = value_root
        self._policy_root = policy_root
        self._index = dict((n, i) for i, (n, _) in enumerate(variables))

    @classmethod
    def load(cls, path):
        with open(path) as f:
            tokens = f.read().split('\n')
        lines = iter(tokens)

        def fields():
            line = next(lines, None)
            if line is None:
                raise ValueError('%s: truncated policy file' % path)
            return line.split()

        head = fields()
        if head != ['sigma_factored_policy', '1']:
            raise ValueError('%s: not a sigma_factored_policy 1 file' % path)
        source = ' '.join(fields()[1:])
        n = int(fields()[1])
        variables = []
        for _ in range(n):
            f = fields()
            variables.append((f[0], f[2:2 + int(f[1])]))
        actions = fields()[2:]
        value_init = float(fields()[1])
        count = int(fields()[1])
        nodes = []
        for i in range(count):
            f = fields()
            if int(f[0]) != i:
                raise ValueError('%s: node %d out of order' % (path, i))
            if f[1] == 'L':
                nodes.append((-1, float(f[2]), []))
            else:
                nodes.append((int(f[2]), 0.0, [int(k) for k in f[3:]]))
        value_root = int(fields()[1])
        policy_root = int(fields()[1])
        return cls(variables, actions, nodes, value_root, policy_root, value_init, source)

    def _values(self, state):
        """{var: value name or index} -> value indices; every variable must be given."""
        out = []
        for name, values in self.variables:
            if name not in state:
                raise KeyError('state has no value for variable %r' % name)
            v = state[name]
            if isinstance(v, int):
                if not 0 <= v < len(values):
                    raise ValueError('%s: index %d out of range' % (name, v))
                out.append(v)
            else:
                if v not in values:
                    raise ValueError('%r is not a value of %s (%s)' % (v, name, values))
                out.append(values.index(v))
        return out

    def _lookup(self, root, state):
        vals = self._values(state)
        n = root
        while self._nodes[n][0] >= 0:
            var, _, kids = self._nodes[n]
            n = kids[vals[var]]
        return self._nodes[n][1]

    def action_index(self, state):
        return int(self._lookup(self._policy_root, state))

    def action(self, state):
        """The policy's action name at a state given as {var: value}."""
        return self.actions[self.action_index(state)]

    def value(self, state):
        return self._lookup(self._value_root, state)


class FactoredBelief(object):
    """Belief tracking over a flattened factored POMDP with factored observations."""

    def __init__(self, model, state_vars, obs_vars):
        self.model = model              # sigma_robot.pomdp.Model
        self.state_vars = state_vars    # [(name, [values])], first most significant
        self.obs_vars = obs_vars
        self.belief = model.b0.copy()

    @classmethod
    def load(cls, path):
        from sigma_robot import pomdp
        state_vars, obs_vars = [], []
        with open(path) as f:
            for line in f:
                if not line.startswith('#'):
                    break
                parts = line.split()
                if len(parts) > 3 and parts[1] == 'sigma_factored':
                    target = state_vars if parts[2] == 'state:' else obs_vars
                    target.append((parts[3], parts[4:]))
        if not state_vars:
            raise ValueError('%s: no "# sigma_factored state:" header (write it with '
                             '`mdp flatten`)' % path)
        return cls(pomdp.Model.load(path), state_vars, obs_vars)

    def reset(self):
        self.belief = self.model.b0.copy()

    def observation_index(self, observation):
        """{obs var: value} -> joint observation index (mixed radix)."""
        z = 0
        for name, values in self.obs_vars:
            if name not in observation:
                raise KeyError('observation has no value for %r' % name)
            v = observation[name]
            if not isinstance(v, int):
                if v not in values:
                    raise ValueError('%r is not a value of %s (%s)' % (v, name, values))
                v = values.index(v)
            z = z * len(values) + v
        return z

    def update(self, action, observation):
        """b <- b^{a,z}; returns p(z | a, b). Raises ValueError for an impossible z."""
        a = self.model.action_index(action) if not isinstance(action, int) else action
        z = self.observation_index(observation)
        p = self.model.observation_probability(self.belief, a, z)
        if p <= 0:
            raise ValueError('observation %r has probability 0 after %r' % (observation,
                                                                              action))
        self.belief = self.model.update_belief(self.belief, a, z)
        return p

    def marginals(self):
        """{state var: {value: probability}}."""
        out = dict((n, dict((v, 0.0) for v in vals)) for n, vals in self.state_vars)
        for s, p in enumerate(self.belief):
            if p == 0:
                continue
            rest = s
            for name, vals in reversed(self.state_vars):
                out[name][vals[rest % len(vals)]] += p
                rest //= len(vals)
        return out

    def most_likely(self):
        """{state var: its most likely value} (the Manager's collapse of §3)."""
        return dict((n, max(d.items(), key=lambda kv: kv[1])[0])
                    for n, d in self.marginals().items())
