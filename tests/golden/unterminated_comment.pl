% expect: 5:1: error[E003]: unterminated block comment
:- type agent = [agent].
:- valuation p(agent) = "golden_valuations.py:is_stuck".
q(X) :- p(X).
/* this comment never ends
r(X) :- q(X).
