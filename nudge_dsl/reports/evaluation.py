"""An evaluation as a fixed-width text table."""

from __future__ import annotations

import math

from nudge_dsl.training.evaluate import Evaluation


def _number(value: float, spec: str) -> str:
    return "n/a" if math.isnan(value) else format(value, spec)


def _share(value: float, width: int) -> str:
    return f"{'n/a' if math.isnan(value) else format(value, '.1%'):>{width}}"


def evaluation_text(result: Evaluation, checkpoint: str = "") -> str:
    how = "deterministic" if result.greedy else "sampled"
    source = f", checkpoint {checkpoint}" if checkpoint else ""
    lines = [
        f"{result.episodes} episodes ({how}{source})",
        f"  success       {result.success_rate:.1%}",
        f"  return        {result.mean_return:.3f} ± {_number(result.return_interval, '.3f')}"
        " (95% interval of the mean)",
        *([] if math.isnan(result.mean_score) else [f"  score         {result.mean_score:g}"]),
        f"  length        {result.mean_length:.1f} steps",
        f"  meta entropy  {_number(result.meta_entropy, '.3f')} nats per decision",
    ]
    if result.options:
        width = max(len(o.name) for o in result.options)
        lines.append(
            f"  {'option':<{width}}  {'share':>6}  {'length':>6}  {'ends/step':>9}"
            f"  {'goal':>6}  {'timeout':>7}  {'learned':>7}"
        )
        for o in result.options:
            lines.append(
                f"  {o.name:<{width}}  {o.share:>6.1%}  {_number(o.mean_length, '6.2f'):>6}"
                f"  {_number(o.termination_rate, '9.3f'):>9}  {_share(o.goal_rate, 6)}"
                f"  {_share(o.timeout_rate, 7)}  {_share(o.learned_rate, 7)}"
            )
    return "\n".join(lines)
