% expect: 3:17: warning[W205]: constant `02` looks like a variable
% A declared constant that looks like a variable.
:- type slot = [02, 1st, 3].
:- valuation free(slot) = "golden_valuations.py:is_stuck".
taken(S) :- free(S), free(02), free(3).
