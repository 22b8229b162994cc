% expect: 8:1: error[E114]: rule weight 1.5 is outside [0, 1]
% expect: 10:1: error[E005]: number `2.0e999` is too large
% Rule weights are probabilities.
:- type agent = [agent].
:- valuation p(agent) = "golden_valuations.py:is_stuck".
0.5 :: a(X) :- p(X).
1 :: b(X) :- p(X).
1.5 :: c(X) :- p(X).
0.0 :: d(X) :- p(X).
2.0e999 :: e(X) :- p(X).
