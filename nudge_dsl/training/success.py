"""Whether an ending episode succeeded, by the rule file's `success` rule (docs/environments.md)."""

from __future__ import annotations

import numpy as np


def successes(rule: str, terminated, truncated, reward, info: dict) -> np.ndarray:
    """(N,) bool for the N environments of one vector step; only rows that end count.

    - "info": `info["is_success"]` at the episode's last step;
    - "goal": the episode terminates (not by the time limit) with a positive last reward;
    - "survival": the episode lasts to the time limit (truncated, not terminated);
    - "auto": "info" in the environments that report `is_success`, "goal" in the rest.
    """
    terminated, truncated = np.asarray(terminated, bool), np.asarray(truncated, bool)
    if rule == "survival":
        return truncated & ~terminated
    ending = terminated | truncated  # `is_success` mid-episode says nothing yet
    goal = terminated & (np.asarray(reward) > 0)
    reported = np.asarray(info.get("_is_success", np.zeros_like(terminated)), bool)
    said = np.asarray(info.get("is_success", np.zeros_like(terminated)), bool) & reported
    if rule == "info":
        return said & ending
    return np.where(reported, said, goal) & ending if rule == "auto" else goal
