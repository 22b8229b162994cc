% expect: 6:20: error[E107]: `win` depends on `not lose`, which depends on `win`
% Negation inside a recursive cycle has no stratified meaning.
:- type agent = [agent].
:- valuation base(agent) = "golden_valuations.py:is_stuck".

win(X) :- base(X), not lose(X).
lose(X) :- base(X), not win(X).
reach(X) :- base(X).
reach(X) :- reach(X), base(X).
