"""Bounds on settings that torch and the CLI share, in a module cheap enough for `--help`."""

MAX_SEED = 2**63 - 1  # torch.manual_seed's limit
MAX_THREADS = 1024
