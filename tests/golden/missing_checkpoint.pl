% expect: 8:23: warning[W208]: `to_elevator`'s checkpoint not_pretrained_yet.pt does not exist
% An option whose checkpoint has not been pretrained yet: `nudge check` shows the warning too.
:- env meetingroom.
:- type agent = [agent].
:- valuation in_elevator(agent).
:- option to_elevator(agent) over [north, east, south, west]
    until in_elevator(agent)
    with checkpoint = "not_pretrained_yet.pt".

to_elevator(agent).
