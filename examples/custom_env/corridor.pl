% A flat logic policy for the Corridor environment in corridor.py, next to this file.
:- env "corridor.py:Corridor" with length = 8.

:- type agent = [agent].

:- valuation goal_left(agent) = "valuations.py".
:- valuation goal_right(agent) = "valuations.py".

:- action step_left(agent) = left.
:- action step_right(agent) = right.

step_left(X) :- goal_left(X).
step_right(X) :- goal_right(X).
