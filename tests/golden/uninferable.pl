% expect: 5:1: error[E120]: the type of argument 1 of `loop` cannot be inferred
% A derived predicate whose argument types no rule body determines.
:- type agent = [agent].
:- valuation p(agent) = "golden_valuations.py:is_stuck".
loop(X) :- loop(X), p(agent).
ok(X) :- p(X).
