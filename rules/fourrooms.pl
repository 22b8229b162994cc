% ω-NUDGE for FourRooms with the hallway options of Sutton, Precup & Singh (1999):
% one option per hallway, which ends on reaching it, and one for the goal. The logic
% meta policy heads for the goal's room: straight there when it is next door, by either
% neighbour when it is opposite. Rooms and hallways are objects; the rules join over them.

:- env fourrooms with max_steps = 100.

:- type agent = [agent].
:- type room = [nw, ne, se, sw].  % clockwise, as the valuation library orders them
:- type hallway = [hn, he, hs, hw].  % hallway h joins room h and the room after it

:- valuation in_room(agent, room).
:- valuation goal_in(room).
:- valuation opposite(room, room).
:- valuation door(hallway, room, room).
:- valuation in_hallway(agent, hallway).
:- valuation at_goal(agent).

:- option to_goal(agent) over [north, east, south, west]
    until at_goal(agent)
    within 40
    with hidden = [64, 64].
:- option to_hn(agent) over [north, east, south, west]
    until in_hallway(agent, hn)
    within 30
    with hidden = [64, 64].
:- option to_he(agent) over [north, east, south, west]
    until in_hallway(agent, he)
    within 30
    with hidden = [64, 64].
:- option to_hs(agent) over [north, east, south, west]
    until in_hallway(agent, hs)
    within 30
    with hidden = [64, 64].
:- option to_hw(agent) over [north, east, south, west]
    until in_hallway(agent, hw)
    within 30
    with hidden = [64, 64].

% the room to enter next: the goal's, when a door leads there; else either neighbour
toward(S) :- in_room(agent, R), goal_in(S), door(_, R, S).
0.5 :: toward(S) :-
    in_room(agent, R),
    opposite(R, T),
    goal_in(T),
    door(_, R, S).
% the hallway that leads there, unless the agent already stands in it
take(H) :- in_room(X, R), toward(S), door(H, R, S), not in_hallway(X, H).

to_goal(X) :- in_room(X, R), goal_in(R).
to_hn(agent) :- take(hn).
to_he(agent) :- take(he).
to_hs(agent) :- take(hs).
to_hw(agent) :- take(hw).
