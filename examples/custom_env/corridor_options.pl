% ω-NUDGE on the Corridor environment in corridor.py: a logic meta policy over one
% neural option whose goal is declared in logic. `nudge train` trains the option from
% its goal; `nudge pretrain corridor_options.pl --option to_goal` trains it alone.
:- env "corridor.py:Corridor" with length = 8.

:- type agent = [agent].

:- valuation goal_left(agent) = "valuations.py".
:- valuation goal_right(agent) = "valuations.py".
:- valuation at_goal(agent) = "valuations.py".

:- option to_goal(agent) over [left, right] until at_goal(agent) within 20.

to_goal(X) :- goal_left(X).
to_goal(X) :- goal_right(X).
