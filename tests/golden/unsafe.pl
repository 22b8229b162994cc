% expect: 11:9: error[E104]: variable `E` in the head is not bound by a positive body atom
% expect: 12:33: error[E104]: variable `E` in `not near` is not bound by a positive body atom
% expect: 13:37: error[E104]: variable `_` in `not near` is not bound by a positive body atom
% expect: 14:12: error[E104]: variable `X` in the head is not bound by a positive body atom
% Variables that no positive body atom binds.
:- type agent = [agent].
:- type enemy = [e1, e2].
:- valuation near(agent, enemy) = "golden_valuations.py:needs_two".
:- valuation safe(agent) = "golden_valuations.py:is_stuck".

flee(X, E) :- safe(X).
calm(X) :- safe(X), not near(X, E).
watch(X) :- near(X, _), not near(X, _).
everywhere(X).
ok(X, E) :- near(X, E), not near(X, e1).
