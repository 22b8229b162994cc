% Imported from the NUDGE rule set kangaroo_style/.
% import-nudge: grounded `X` to `img` in `up_ladder(X):-on_ladder(P,L),on_pl_player(P,PL),on_pl_ladder(L,PL).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `right_ladder(X):-left_of_ladder(P,L),on_pl_player(P,PL),on_pl_ladder(L,PL).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `left_ladder(X):-right_of_ladder(P,L),on_pl_player(P,PL),on_pl_ladder(L,PL).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `fire_monkey(X):-close_by_monkey(P,M).`: no body literal binds it, and `image` has one constant

:- env kangaroo_style.

:- type image = [img].
:- type player = [obj1].
:- type ladder = [obj2, obj3, obj4].
:- type platform = [obj5, obj6, obj7, obj8].
:- type monkey = [obj9, obj10].

:- valuation on_ladder(player, ladder).
:- valuation on_pl_player(player, platform).
:- valuation on_pl_ladder(ladder, platform).
:- valuation left_of_ladder(player, ladder).
:- valuation right_of_ladder(player, ladder).
:- valuation close_by_monkey(player, monkey).

:- action up_ladder(image) = up.
:- action right_ladder(image) = right.
:- action left_ladder(image) = left.
:- action fire_monkey(image) = fire.

up_ladder(img) :- on_ladder(P, L), on_pl_player(P, PL), on_pl_ladder(L, PL).
right_ladder(img) :-
    left_of_ladder(P, L),
    on_pl_player(P, PL),
    on_pl_ladder(L, PL).
left_ladder(img) :-
    right_of_ladder(P, L),
    on_pl_player(P, PL),
    on_pl_ladder(L, PL).
fire_monkey(img) :- close_by_monkey(P, M).
