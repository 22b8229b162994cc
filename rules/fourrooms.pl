% A logic meta policy for FourRooms over three doorway options: go straight for the
% goal when it is in the agent's room, otherwise head for the doorway on the side of the
% ring that leads to the goal's room. Rooms are objects; the rules join over them.

:- env fourrooms with max_steps = 100.

:- type agent = [agent].
:- type room = [nw, ne, se, sw].  % clockwise, as the valuation library orders them

:- valuation in_room(agent, room).
:- valuation goal_in(room).
:- valuation clockwise_of(room, room).
:- valuation opposite(room, room).

:- option to_goal(agent) over [north, east, south, west] with hidden = [16, 16].
:- option clockwise_door(agent) over [north, east, south, west]
    with hidden = [16, 16].
:- option counterclockwise_door(agent) over [north, east, south, west]
    with hidden = [16, 16].

to_goal(X) :- in_room(X, R), goal_in(R).
clockwise_door(X) :- in_room(X, R), clockwise_of(R, S), goal_in(S).
counterclockwise_door(X) :- in_room(X, R), clockwise_of(S, R), goal_in(S).
0.5 :: clockwise_door(X) :- in_room(X, R), opposite(R, S), goal_in(S).
0.5 :: counterclockwise_door(X) :- in_room(X, R), opposite(R, S), goal_in(S).
