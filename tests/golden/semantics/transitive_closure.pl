% Transitive closure; d0(c1, c5) is false (c5 reaches only itself).
% facts: v4(c1, c4) v4(c3, c1) v4(c4, c3) v4(c4, c4) v4(c5, c5)
:- type t = [c0, c1, c2, c3, c4, c5].
:- valuation v4(t, t).

1.0 :: d0(X, Y) :- v4(X, Y).
1.0 :: d0(X, Y) :- d0(X, Z), d0(Z, Y).
