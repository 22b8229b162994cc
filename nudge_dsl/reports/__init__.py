"""Reports on rule programs and trained runs: learned rules, rule graphs, evaluation
tables, episodes with explanations, distillation and plots."""

from .learned import (
    LearnedRule,
    learned_json,
    learned_program,
    learned_rules,
    run_rules,
    run_weights,
    weighted_program,
)

__all__ = [
    "LearnedRule",
    "learned_json",
    "learned_program",
    "learned_rules",
    "run_rules",
    "run_weights",
    "weighted_program",
]
