"""Environments and their valuation libraries (installed as `nudge_dsl.envs`)."""
