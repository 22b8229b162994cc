% Every d is false (no base case), so k, which negates two of them, is true.
% facts: all
:- type t = [c0, c1, c2, c3, c4, c5].
:- valuation v(t).
:- valuation u.

1.0 :: d(X, Y) :- d(_, X), v(Y).
1.0 :: k :- u, not d(c0, c0), not d(c1, c1).
