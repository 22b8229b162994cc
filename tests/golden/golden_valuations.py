"""Valuation functions that the golden rule files bind by file name."""


def is_stuck(obs, agent):
    return obs[:, 0] * 0


def far_from_target(obs, agent):
    return (obs[:, 2].abs() + obs[:, 3].abs() > 5).float()


def needs_two(obs, agent, other):
    return obs[:, 0]
