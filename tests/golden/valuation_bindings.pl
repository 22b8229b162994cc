% expect: 9:29: error[E108]: valuation `stuck/1`: `golden_valuations.py` has no function `stuck`
% expect: 11:27: error[E109]: `golden_valuations.py:needs_two` takes 3 positional parameters, but `two/1` passes 2: the observation batch and 1 argument
% expect: 13:28: error[E108]: valuation `gone/1`: no file `missing_file.py` next to the rule file
% expect: 14:29: error[E108]: valuation `nomod/1`: no module named `no_such_package`
% expect: 15:14: error[E108]: valuation `unbound` names no function and no environment
% Valuation functions are found and their arity checked when the file is checked.
:- type agent = [agent].
:- type enemy = [e1].
:- valuation stuck(agent) = "golden_valuations.py".
:- valuation is_stuck(agent) = "golden_valuations.py".
:- valuation two(agent) = "golden_valuations.py:needs_two".
:- valuation pair(agent, enemy) = "golden_valuations.py:needs_two".
:- valuation gone(agent) = "missing_file.py".
:- valuation nomod(agent) = "no_such_package.vals:f".
:- valuation unbound(agent).

r(X) :- stuck(X), is_stuck(X), two(X), pair(X, e1), gone(X), nomod(X), unbound(X).
