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
    bel.update('listen', {})            # observation variables left out are summed over
    bel.set_state({...}); bel.set_marginals({'tiger-location': {'tiger-left': 0.7}})
    bel.update('N', {'oal': 'false'}, beta=step_beta(k, 120))   # Δχ step k of a multi-step action

See docs/pomdp_factored.md.
"""


def step_beta(k, K):
    """beta_k = min(1, k / K_a) (src/pomdp/multistep.h): k counts the current Δχ step."""
    if K < 1 or k < 0:
        raise ValueError('step_beta needs k >= 0 and K >= 1 (got k=%r, K=%r)' % (k, K))
    return min(1.0, float(k) / K)


def step_hazard(k, K):
    """1 / (K - k + 1) for k <= K (1 after): the per-step mixture weight under which the
    action has completed by step k with probability exactly k / K (prod_j (1 - h_j) =
    1 - k / K). Applying beta_k = k / K itself at every step instead makes an action look
    complete after ~sqrt(2K) steps (prod_j (1 - j / K) ~ exp(-k^2 / 2K): 15 s of a 120-s
    navigation leave 39 %, 30 s 2 %); docs/messenger_models.md."""
    if K < 1 or k < 1:
        raise ValueError('step_hazard needs k >= 1 and K >= 1 (got k=%r, K=%r)' % (k, K))
    return 1.0 if k >= K else 1.0 / (K - k + 1)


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

    def state_index(self, state):
        """{state var: value} (names or indices, every variable) -> flat state index."""
        s = 0
        for name, values in self.state_vars:
            if name not in state:
                raise KeyError('state has no value for %r' % name)
            v = state[name]
            if not isinstance(v, int):
                if v not in values:
                    raise ValueError('%r is not a value of %s (%s)' % (v, name, values))
                v = values.index(v)
            s = s * len(values) + v
        return s

    def set_state(self, state):
        """The belief becomes certain of one state given as {var: value}."""
        import numpy
        b = numpy.zeros(self.model.num_states)
        b[self.state_index(state)] = 1.0
        self.belief = b

    def set_marginals(self, marginals):
        """The belief becomes the product of independent marginals {var: {value: p}}; a
        variable left out is uniform."""
        import numpy
        b = numpy.ones(1)
        for name, values in self.state_vars:
            m = marginals.get(name)
            if m is None:
                p = numpy.full(len(values), 1.0 / len(values))
            else:
                unknown = set(m) - set(values)
                if unknown:
                    raise ValueError('%s has no value %s' % (name, sorted(unknown)))
                p = numpy.array([float(m.get(v, 0.0)) for v in values])
                if p.sum() <= 0:
                    raise ValueError('marginal of %s sums to 0' % name)
                p = p / p.sum()
            b = numpy.kron(b, p)   # the earlier variable is the more significant digit
        self.belief = b

    def observation_index(self, observation):
        """{obs var: value} (every variable) -> joint observation index (mixed radix)."""
        idx = self.observation_indices(observation)
        if len(idx) != 1:
            missing = [n for n, _ in self.obs_vars if n not in observation]
            raise KeyError('observation has no value for %s' % missing)
        return idx[0]

    def observation_indices(self, observation):
        """Every joint observation index consistent with a partial {obs var: value}: a
        variable left out may take any of its values."""
        unknown = set(observation) - set(n for n, _ in self.obs_vars)
        if unknown:
            raise KeyError('%s: not observation variables (%s)'
                           % (sorted(unknown), [n for n, _ in self.obs_vars]))
        zs = [0]
        for name, values in self.obs_vars:
            if name in observation:
                v = observation[name]
                if not isinstance(v, int):
                    if v not in values:
                        raise ValueError('%r is not a value of %s (%s)' % (v, name, values))
                    v = values.index(v)
                elif not 0 <= v < len(values):
                    raise ValueError('%s: index %d out of range' % (name, v))
                choices = [v]
            else:
                choices = range(len(values))
            zs = [z * len(values) + c for z in zs for c in choices]
        return zs

    def update(self, action, observation, beta=1.0, running_observation=None):
        """b <- b^{a,z}; returns p(z | a, b). `observation` is {obs var: value}; variables left
        out are summed over (b' = sum_z p(z|a,b) b^{a,z} / sum_z p(z|a,b)). beta < 1 is the
        Δχ step of a multi-step action (thesis §4.1.2, joint mixture, k known):
        p(s'|s) = (1 - beta) [s' = s] + beta T_a(s, s'), with beta = step_beta(k, K_a).
        running_observation: the action whose observation model holds while `action` has not
        completed (its behaviour silent, only the always-on sensors reporting; the messenger
        uses 'W'): b' ~ (1 - beta) b O_run(z) + beta (T_a^T b) O_a(z). Default: O_a for both.
        Raises ValueError for an impossible observation."""
        import numpy
        a = self.model.action_index(action) if not isinstance(action, int) else action
        if not 0.0 <= beta <= 1.0:
            raise ValueError('beta must be in [0, 1], got %g' % beta)
        b = self.belief
        total, acc = 0.0, numpy.zeros(len(b))
        for z in self.observation_indices(observation):
            p = self.model.observation_probability(b, a, z) if beta > 0 else 0.0
            stay = None
            if beta < 1:
                stay = b * self.model.observation_likelihood(
                    a if running_observation is None else running_observation, z)
            pz = beta * p + (0.0 if stay is None else (1 - beta) * stay.sum())
            if pz <= 0:
                continue
            acc += (beta * p) * (self.model.update_belief(b, a, z) if p > 0 else 0.0)
            if stay is not None:
                acc += (1 - beta) * stay
            total += pz
        if total <= 0:
            raise ValueError('observation %r has probability 0 after %r' % (observation,
                                                                              action))
        self.belief = acc / total
        return total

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
