% A recursive rule without a base case: the least model is empty, whatever v0 holds.
% facts: all
:- type t = [c0, c1, c2, c3, c4, c5].
:- valuation v0(t, t, t).

1.0 :: d0(X, Y) :- d0(_, X), v0(Y, _, _).
