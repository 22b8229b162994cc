% ω-NUDGE for Atari Kangaroo through OCAtari (the `[atari]` extra): climb from floor to
% floor to the child (reaching it starts the next level on the bottom floor), and punch a
% monkey that comes close. Each stage is an option with a goal; the rules choose.

:- env gym("ALE/Kangaroo-v5") with features = "nudge_dsl.envs.atari:Kangaroo".

:- type roo = [player].
:- type floor = [floor1, floor2, floor3, floor4].
:- type monkey = [monkey1, monkey2, monkey3, monkey4].

:- valuation on_floor(roo, floor).
:- valuation monkey_close(roo, monkey).

:- option climb_to_2(roo) over [noop, up, right, left]
    until on_floor(player, floor2)
    within 200
    with hidden = [64, 64].
:- option climb_to_3(roo) over [noop, up, right, left]
    until on_floor(player, floor3)
    within 200
    with hidden = [64, 64].
:- option climb_to_4(roo) over [noop, up, right, left]
    until on_floor(player, floor4)
    within 200
    with hidden = [64, 64].
:- option to_child(roo) over [noop, up, right, left]
    until on_floor(player, floor1)
    within 200
    with hidden = [64, 64].
:- option punch(roo) over [fire, left_fire, right_fire, noop]
    until not threatened(player)
    within 16
    with hidden = [64, 64].

threatened(R) :- monkey_close(R, _M).

punch(R) :- threatened(R).
climb_to_2(R) :- on_floor(R, floor1), not threatened(R).
climb_to_3(R) :- on_floor(R, floor2), not threatened(R).
climb_to_4(R) :- on_floor(R, floor3), not threatened(R).
to_child(R) :- on_floor(R, floor4), not threatened(R).
