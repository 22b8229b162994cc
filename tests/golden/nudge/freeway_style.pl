% Imported from the NUDGE rule set freeway_style/.
% import-nudge: dropped NUDGE's typing literals `type(O, tag)`: each variable's type comes from its other literals (chicken → oagent, car → ocar), and a relation is false for an absent object
% import-nudge: `up(X):-type(O1,chicken).` became a fact: its typing literals were its only test (that such an object is present)
% import-nudge: grounded `X` to `img` in `up(X).`: a fact, and `image` has one constant
% import-nudge: grounded `X` to `img` in `noop_wait_right(X):-on_right(O2,O1),above_row(O2,O1),closeby(O2,O1),bottom5car(O2).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `noop_wait_left(X):-on_left(O2,O1),above_row(O2,O1),closeby(O2,O1),top5car(O2).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `down_back_right(X):-on_right(O2,O1),same_row(O2,O1),closeby(O2,O1),bottom5car(O2).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `down_back_left(X):-on_left(O2,O1),same_row(O2,O1),closeby(O2,O1),top5car(O2).`: no body literal binds it, and `image` has one constant

:- env freeway_style.

:- type image = [img].
:- type oagent = [obj1].
:- type ocar = [obj3, obj4, obj5, obj6, obj7, obj8, obj9, obj10, obj11, obj12].

:- valuation closeby(ocar, oagent).
:- valuation on_left(ocar, oagent).
:- valuation on_right(ocar, oagent).
:- valuation same_row(ocar, oagent).
:- valuation above_row(ocar, oagent).
:- valuation top5car(ocar).
:- valuation bottom5car(ocar).

:- action up(image) = up.
:- action noop_wait_right(image) = noop.
:- action noop_wait_left(image) = noop.
:- action down_back_right(image) = down.
:- action down_back_left(image) = down.

up(img).
noop_wait_right(img) :-
    on_right(O2, O1),
    above_row(O2, O1),
    closeby(O2, O1),
    bottom5car(O2).
noop_wait_left(img) :-
    on_left(O2, O1),
    above_row(O2, O1),
    closeby(O2, O1),
    top5car(O2).
down_back_right(img) :-
    on_right(O2, O1),
    same_row(O2, O1),
    closeby(O2, O1),
    bottom5car(O2).
down_back_left(img) :-
    on_left(O2, O1),
    same_row(O2, O1),
    closeby(O2, O1),
    top5car(O2).
