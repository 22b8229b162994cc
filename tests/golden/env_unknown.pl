% expect: 2:8: error[E111]: unknown environment `meetingrom`
:- env meetingrom with n_floors = 4.
:- type agent = [agent].
:- valuation below_target(agent).
:- action go_up(agent) = next.
go_up(X) :- below_target(X).
