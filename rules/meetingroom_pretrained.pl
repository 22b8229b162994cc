% ω-NUDGE for MeetingRoom with pretrained options (thesis §4.2): to_target and
% to_elevator were trained alone on single-floor sub-tasks and keep their actor
% frozen; their critics (whose sub-task values are on another reward scale) and
% terminators adapt, and the switch_floor option learns from scratch.
% Reproduce the checkpoints with:
%   nudge pretrain rules/meetingroom.pl --option to_target --goal target \
%       --steps 2000000 -o rules/pretrained/to_target.pt
%   nudge pretrain rules/meetingroom.pl --option to_elevator --goal elevator \
%       --steps 2000000 -o rules/pretrained/to_elevator.pt

:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.

:- type agent = [agent].

:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
:- valuation in_elevator(agent).

:- option to_target(agent) over [north, east, south, west, next, prev]
    with checkpoint = "pretrained/to_target.pt", frozen = [actor].
:- option to_elevator(agent) over [north, east, south, west, next, prev]
    with checkpoint = "pretrained/to_elevator.pt", frozen = [actor].
:- option switch_floor(agent) over [north, east, south, west, next, prev]
    with hidden = [16, 16].

to_target(X) :- on_target_floor(X).
to_elevator(X) :- below_target(X).
to_elevator(X) :- above_target(X).
switch_floor(X) :- in_elevator(X), not_on_target_floor(X).
