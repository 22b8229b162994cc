% Imported from the NUDGE rule set getout_style/.
% import-nudge: renamed `type` to `type_` (a reserved word of the rule language)
% import-nudge: grounded `X` to `img` in `jump(X):-type_(O1,agent),type_(O2,enemy),close_by(O1,O2).`: no body literal binds it, and `image` has one constant

:- env getout_style.

:- type object = [obj1, obj2, obj3, obj4].
:- type type_ = [agent, key, door, enemy].
:- type image = [img].

:- valuation type_(object, type_).
:- valuation on_left(object, object).
:- valuation on_right(object, object).
:- valuation have_key(image).
:- valuation not_have_key(image).
:- valuation close_by(object, object).

:- action jump(image) = jump.
:- action left_go_get_key(image) = left.
:- action right_go_get_key(image) = right.
:- action left_go_to_door(image) = left.
:- action right_go_to_door(image) = right.

jump(img) :- type_(O1, agent), type_(O2, enemy), close_by(O1, O2).
left_go_get_key(X) :-
    type_(O1, agent),
    type_(O2, key),
    on_left(O2, O1),
    not_have_key(X).
right_go_get_key(X) :-
    type_(O1, agent),
    type_(O2, key),
    on_right(O2, O1),
    not_have_key(X).
left_go_to_door(X) :-
    type_(O1, agent),
    type_(O2, door),
    on_left(O2, O1),
    have_key(X).
right_go_to_door(X) :-
    type_(O1, agent),
    type_(O2, door),
    on_right(O2, O1),
    have_key(X).
