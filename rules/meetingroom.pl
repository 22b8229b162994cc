% ω-NUDGE meta policy for MeetingRoom (thesis Figure 4.4).
% A logic meta policy chooses among three neural options over the six primitive
% actions. Each option ends when its sub-goal holds (or after its time-out) and learns
% from reaching it, so the options train from scratch inside `nudge train`. They also
% take the whole environment reward (`extrinsic = 1.0`): MeetingRoom's reward is shaped by
% the distance to the target, and every sub-goal lies on the way there.

:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.

% The whole state is one object: loops over cells happen inside the valuations.
:- type agent = [agent].

:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
:- valuation in_elevator(agent).
:- valuation at_target(agent).

:- option to_target(agent) over [north, east, south, west, next, prev]
    until at_target(agent)
    within 40
    with hidden = [64, 64], extrinsic = 1.0.
:- option to_elevator(agent) over [north, east, south, west, next, prev]
    until in_elevator(agent)
    within 40
    with hidden = [64, 64], extrinsic = 1.0.
:- option switch_floor(agent) over [north, east, south, west, next, prev]
    until on_target_floor(agent)
    within 10
    with hidden = [64, 64], extrinsic = 1.0.

to_target(X) :- on_target_floor(X).
to_elevator(X) :- below_target(X).
to_elevator(X) :- above_target(X).
switch_floor(X) :- in_elevator(X), not_on_target_floor(X).
