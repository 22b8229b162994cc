% expect: 11:26: error[E103]: `E` is an `enemy` as argument 2 of `threat` but an `agent` as argument 1 of `threat`, so the rule can never fire
% expect: 12:25: error[E103]: `agent` is an `agent`, but argument 2 of `threat` is an `enemy`, so the rule can never fire
% Types of derived predicates are inferred from the rules that define them.
:- type agent = [agent].
:- type enemy = [e1, e2].
:- valuation near(agent, enemy) = "golden_valuations.py:needs_two".
:- valuation armed(enemy) = "golden_valuations.py:is_stuck".

threat(X, E) :- near(X, E), armed(E).
danger(X) :- threat(X, _).
confused(E) :- threat(E, E).
worried(X) :- threat(X, agent).
