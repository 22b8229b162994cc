% ω-NUDGE meta policy for MeetingRoom (thesis Figure 4.4).
% A logic meta policy chooses among three neural options; each option is an
% intra-option policy over the six primitive actions with its own terminator.

:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.

% The whole state is one object: loops over cells happen inside the valuations.
:- type agent = [agent].

:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
:- valuation in_elevator(agent).

:- option to_target(agent) over [north, east, south, west, next, prev]
    with hidden = [16, 16].
:- option to_elevator(agent) over [north, east, south, west, next, prev]
    with hidden = [16, 16].
:- option switch_floor(agent) over [north, east, south, west, next, prev]
    with hidden = [16, 16].

to_target(X) :- on_target_floor(X).
to_elevator(X) :- below_target(X).
to_elevator(X) :- above_target(X).
switch_floor(X) :- in_elevator(X), not_on_target_floor(X).
