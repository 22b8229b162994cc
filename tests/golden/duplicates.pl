% expect: 7:9: error[E106]: type `agent` is declared twice
% expect: 8:18: error[E106]: constant `agent` already belongs to type `agent`
% expect: 10:14: error[E106]: `p` is already declared as a valuation on line 9
% expect: 15:1: warning[W202]: this rule repeats the rule on line 14
% Things declared or written twice.
:- type agent = [agent].
:- type agent = [other].
:- type thing = [agent, box].
:- valuation p(agent) = "golden_valuations.py:is_stuck".
:- valuation p(agent) = "golden_valuations.py:is_stuck".
:- valuation r(agent) = "golden_valuations.py:is_stuck".
:- valuation n(thing) = "golden_valuations.py:is_stuck".

q(X) :- p(X), r(X).
q(Y) :- r(Y), p(Y).
s(Z) :- n(Z).
