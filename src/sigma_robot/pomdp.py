"""POMDP toolkit for the supervisor: models, beliefs and alpha-vector policies.

Re-exports the compiled module ``sigma_robot._pomdp`` (built by catkin from
``src/pomdp/python/pomdp_module.cc``; source ``devel/setup.bash`` first)::

    from sigma_robot import pomdp
    m = pomdp.Model.load('models/benchmarks/tiger.95.POMDP')
    pol = pomdp.Policy.load('tiger.alpha', m)
    b = m.b0
    a = pol.action(b)                        # index; m.action_names[a] is its name
    b = m.update_belief(b, a, 'tiger-left')  # names or indices
    v = pol.value(b)                         # V(b)

See docs/pomdp.md.
"""
try:
    from sigma_robot._pomdp import (Model, Policy, ParseError, solve_perseus, solve_hsvi,
                                    solve_qmdp, evaluate, positive_reward_share)
except ImportError as e:  # pragma: no cover - explains the usual cause
    raise ImportError('sigma_robot._pomdp is not built or not on PYTHONPATH (build the '
                      'sigma_pomdp_py target and source devel/setup.bash): %s' % e)

__all__ = ['Model', 'Policy', 'ParseError', 'solve_perseus', 'solve_hsvi', 'solve_qmdp',
           'evaluate', 'positive_reward_share']
