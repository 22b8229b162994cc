% Two valuations that break the contract: one returns the wrong shape, one leaves [0, 1].
:- env "../../../examples/custom_env/corridor.py:Corridor" with length = 8.

:- type agent = [agent].
:- type side = [left, right].

:- valuation goal_on(agent, side) = "broken_valuations.py".
:- valuation distance(agent) = "broken_valuations.py".
:- valuation at_goal(agent) = "../../../examples/custom_env/valuations.py".

:- action step_left(agent) = left.
:- action step_right(agent) = right.

step_left(X) :- goal_on(X, left), distance(X).
step_right(X) :- goal_on(X, right), not at_goal(X).
